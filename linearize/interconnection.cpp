#include "linearize/interconnection.hpp"

#include <Eigen/LU>

#include "common/error.hpp"

namespace hale::linearize {

void Interconnection::add_block(const std::string& name, StateSpace system) {
  system.validate();
  HALE_DEMAND(name.find('.') == std::string::npos, "block name without '.': " + name);
  for (const auto& n : block_names_) HALE_DEMAND(n != name, "duplicate block " + name);
  block_names_.push_back(name);
  blocks_.push_back(std::move(system));
}

int Interconnection::block_index(const std::string& address, std::string& channel) const {
  const auto dot = address.find('.');
  HALE_DEMAND(dot != std::string::npos, "channel address 'block.channel': " + address);
  const std::string block = address.substr(0, dot);
  channel = address.substr(dot + 1);
  for (std::size_t i = 0; i < block_names_.size(); ++i)
    if (block_names_[i] == block) return static_cast<int>(i);
  throw LogicError("interconnection has no block '" + block + "' (" + address + ")");
}

Interconnection::Port Interconnection::input_port(const std::string& address) const {
  std::string channel;
  const int b = block_index(address, channel);
  return {b, blocks_[static_cast<std::size_t>(b)].input(channel)};
}

Interconnection::Port Interconnection::output_port(const std::string& address) const {
  std::string channel;
  const int b = block_index(address, channel);
  return {b, blocks_[static_cast<std::size_t>(b)].output(channel)};
}

int Interconnection::external_index(std::vector<std::string>& names, const std::string& name) {
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return static_cast<int>(i);
  names.push_back(name);
  return static_cast<int>(names.size()) - 1;
}

void Interconnection::connect(const std::string& from_output, const std::string& to_input,
                              double gain) {
  connections_.push_back({input_port(to_input), output_port(from_output), 0, gain});
}

void Interconnection::external_input(const std::string& name, const std::string& to_input,
                                     double gain) {
  inputs_.push_back({input_port(to_input), {}, external_index(external_inputs_, name), gain});
}

void Interconnection::external_output(const std::string& name, const std::string& from_output,
                                      double gain) {
  outputs_.push_back({output_port(from_output), {}, external_index(external_outputs_, name), gain});
}

void Interconnection::hold_zero(const std::string& to_input) {
  held_.push_back(input_port(to_input));
}

StateSpace Interconnection::build() const {
  const std::size_t nb = blocks_.size();
  std::vector<int> x0(nb + 1, 0), u0(nb + 1, 0), y0(nb + 1, 0);
  for (std::size_t i = 0; i < nb; ++i) {
    x0[i + 1] = x0[i] + blocks_[i].nx();
    u0[i + 1] = u0[i] + blocks_[i].nu();
    y0[i + 1] = y0[i] + blocks_[i].ny();
  }
  const int nx = x0[nb], nu = u0[nb], ny = y0[nb];
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(nx, nx), B = Eigen::MatrixXd::Zero(nx, nu);
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(ny, nx), D = Eigen::MatrixXd::Zero(ny, nu);
  StateSpace out;
  for (std::size_t i = 0; i < nb; ++i) {
    const StateSpace& s = blocks_[i];
    A.block(x0[i], x0[i], s.nx(), s.nx()) = s.a;
    B.block(x0[i], u0[i], s.nx(), s.nu()) = s.b;
    C.block(y0[i], x0[i], s.ny(), s.nx()) = s.c;
    D.block(y0[i], u0[i], s.ny(), s.nu()) = s.d;
    for (const auto& n : s.state_names) out.state_names.push_back(block_names_[i] + "." + n);
  }
  const auto flat_in = [&](const Port& p) {
    return u0[static_cast<std::size_t>(p.block)] + p.channel;
  };
  const auto flat_out = [&](const Port& p) {
    return y0[static_cast<std::size_t>(p.block)] + p.channel;
  };

  const int nr = static_cast<int>(external_inputs_.size());
  const int nz = static_cast<int>(external_outputs_.size());
  Eigen::MatrixXd F = Eigen::MatrixXd::Zero(nu, ny), E = Eigen::MatrixXd::Zero(nu, nr);
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(nz, ny);
  std::vector<bool> driven(static_cast<std::size_t>(nu), false);
  for (const auto& l : connections_) {
    F(flat_in(l.port), flat_out(l.source)) += l.gain;
    driven[static_cast<std::size_t>(flat_in(l.port))] = true;
  }
  for (const auto& l : inputs_) {
    E(flat_in(l.port), l.external) += l.gain;
    driven[static_cast<std::size_t>(flat_in(l.port))] = true;
  }
  for (const auto& p : held_) driven[static_cast<std::size_t>(flat_in(p))] = true;
  for (const auto& l : outputs_) H(l.external, flat_out(l.port)) += l.gain;
  for (std::size_t i = 0; i < nb; ++i)
    for (int j = 0; j < blocks_[i].nu(); ++j)
      if (!driven[static_cast<std::size_t>(u0[i] + j)])
        throw LogicError("interconnection: input " + block_names_[i] + "." +
                         blocks_[i].input_names[static_cast<std::size_t>(j)] +
                         " is neither connected, an external input nor held at zero");

  // u = F y + E r and y = C x + D u: (I - F D) u = F C x + E r.
  const Eigen::MatrixXd M = Eigen::MatrixXd::Identity(nu, nu) - F * D;
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(M);
  if (nu > 0 && !lu.isInvertible())
    throw LogicError("interconnection: algebraic loop I - F D is singular (ill-posed wiring)");
  // Eigen's triangular solve binds a reference to the data of an empty right-hand side (null):
  // undefined behaviour for a loop without states or without external inputs, so those are zero.
  const auto solve = [&](const Eigen::MatrixXd& rhs) {
    return nu > 0 && rhs.cols() > 0 ? Eigen::MatrixXd(lu.solve(rhs))
                                    : Eigen::MatrixXd::Zero(nu, rhs.cols());
  };
  const Eigen::MatrixXd Ux = solve(F * C);
  const Eigen::MatrixXd Ur = solve(E);
  out.a = A + B * Ux;
  out.b = B * Ur;
  out.c = H * (C + D * Ux);
  out.d = H * D * Ur;
  out.input_names = external_inputs_;
  out.output_names = external_outputs_;
  out.validate();
  return out;
}

}  // namespace hale::linearize
