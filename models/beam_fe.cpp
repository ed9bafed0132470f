#include "models/beam_fe.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>

#include "common/error.hpp"
#include "common/interpolation.hpp"

namespace hale::models {
namespace {

using Matrix12d = Eigen::Matrix<double, 12, 12>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d s;
  s << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return s;
}

// Section properties at |y|, linear between stations (the stations span is checked on loading).
BeamStation section_at(const std::vector<BeamStation>& stations, double y_m) {
  const double y = std::clamp(y_m, stations.front().y_m, stations.back().y_m);
  std::vector<double> ys;
  for (const BeamStation& st : stations) ys.push_back(st.y_m);
  const Segment seg = locate_clamped(ys, y);
  const BeamStation& a = stations[seg.index];
  const BeamStation& b = stations[seg.index + 1];
  const auto at = [w = seg.weight](double p, double q) { return lerp(p, q, w); };
  BeamStation s;
  s.y_m = y;
  s.elastic_axis_x_m = at(a.elastic_axis_x_m, b.elastic_axis_x_m);
  s.elastic_axis_z_m = at(a.elastic_axis_z_m, b.elastic_axis_z_m);
  s.ei_flap_nm2 = at(a.ei_flap_nm2, b.ei_flap_nm2);
  s.ei_lag_nm2 = at(a.ei_lag_nm2, b.ei_lag_nm2);
  s.gj_nm2 = at(a.gj_nm2, b.gj_nm2);
  s.ea_n = at(a.ea_n, b.ea_n);
  s.mass_per_length_kgpm = at(a.mass_per_length_kgpm, b.mass_per_length_kgpm);
  s.torsional_inertia_kgm2pm = at(a.torsional_inertia_kgm2pm, b.torsional_inertia_kgm2pm);
  s.cg_offset_m = at(a.cg_offset_m, b.cg_offset_m);
  return s;
}

// Local element DOFs per node: u1 (axial), u2 (lag, aft), u3 (flap), th1 (twist), th2, th3.
// Flap slope du3/ds = -th2, lag slope du2/ds = th3 (right-hand rotations about e2 and e3).
struct Hermite {
  double h1, h2, h3, h4;      // values
  double d1, d2, d3, d4;      // first derivatives d/ds
  double dd1, dd2, dd3, dd4;  // second derivatives d2/ds2
};

Hermite hermite(double xi, double h) {
  const double x2 = xi * xi;
  const double x3 = x2 * xi;
  return {1.0 - 3.0 * x2 + 2.0 * x3,    h * (xi - 2.0 * x2 + x3),
          3.0 * x2 - 2.0 * x3,          h * (x3 - x2),
          (-6.0 * xi + 6.0 * x2) / h,   1.0 - 4.0 * xi + 3.0 * x2,
          (6.0 * xi - 6.0 * x2) / h,    3.0 * x2 - 2.0 * xi,
          (-6.0 + 12.0 * xi) / (h * h), (-4.0 + 6.0 * xi) / h,
          (6.0 - 12.0 * xi) / (h * h),  (-2.0 + 6.0 * xi) / h};
}

// 6 x 12: local axis displacement and rotation at xi from the local nodal DOFs.
Eigen::Matrix<double, 6, 12> local_shape(double xi, double h) {
  const Hermite H = hermite(xi, h);
  Eigen::Matrix<double, 6, 12> n = Eigen::Matrix<double, 6, 12>::Zero();
  n(0, 0) = 1.0 - xi;
  n(0, 6) = xi;
  n(1, 1) = H.h1;
  n(1, 5) = H.h2;
  n(1, 7) = H.h3;
  n(1, 11) = H.h4;
  n(2, 2) = H.h1;
  n(2, 4) = -H.h2;
  n(2, 8) = H.h3;
  n(2, 10) = -H.h4;
  n(3, 3) = 1.0 - xi;
  n(3, 9) = xi;
  n(4, 2) = -H.d1;  // th2 = -du3/ds
  n(4, 4) = H.d2;
  n(4, 8) = -H.d3;
  n(4, 10) = H.d4;
  n(5, 1) = H.d1;  // th3 = du2/ds
  n(5, 5) = H.d2;
  n(5, 7) = H.d3;
  n(5, 11) = H.d4;
  return n;
}

// 4 x 12 strains in StrainKind order: axial strain, twist rate, flap and lag curvature.
Eigen::Matrix<double, 4, 12> local_strain(double xi, double h) {
  const Hermite H = hermite(xi, h);
  Eigen::Matrix<double, 4, 12> b = Eigen::Matrix<double, 4, 12>::Zero();
  b(0, 0) = -1.0 / h;
  b(0, 6) = 1.0 / h;
  b(1, 3) = -1.0 / h;
  b(1, 9) = 1.0 / h;
  b(2, 2) = H.dd1;
  b(2, 4) = -H.dd2;
  b(2, 8) = H.dd3;
  b(2, 10) = -H.dd4;
  b(3, 1) = H.dd1;
  b(3, 5) = H.dd2;
  b(3, 7) = H.dd3;
  b(3, 11) = H.dd4;
  return b;
}

Matrix12d element_rotation(const Eigen::Matrix3d& frame) {
  Matrix12d t = Matrix12d::Zero();
  for (int k = 0; k < 4; ++k) t.block<3, 3>(3 * k, 3 * k) = frame;
  return t;
}

// Section mass per unit length in the element frame: a rigid section with its CG at e aft of the
// axis, torsional inertia I about the axis; bending rotary inertia is neglected (Euler-Bernoulli)
// except the part m e^2 that the CG offset adds, which keeps the matrix positive semi-definite.
Matrix6d section_mass(const BeamStation& s) {
  const double m = s.mass_per_length_kgpm;
  const double e = s.cg_offset_m;
  const Eigen::Matrix3d r = skew(Eigen::Vector3d(0.0, e, 0.0));
  Matrix6d ms = Matrix6d::Zero();
  ms.topLeftCorner<3, 3>() = m * Eigen::Matrix3d::Identity();
  ms.topRightCorner<3, 3>() = -m * r;
  ms.bottomLeftCorner<3, 3>() = m * r;
  ms(3, 3) = s.torsional_inertia_kgm2pm;
  ms(5, 5) = m * e * e;
  return ms;
}

// Rigid body of mass m, CG at r from the node, inertia j about its CG, in node DOFs.
Matrix6d rigid_mass(double m, const Eigen::Vector3d& r, const Eigen::Matrix3d& j) {
  const Eigen::Matrix3d rx = skew(r);
  Matrix6d mm;
  mm.topLeftCorner<3, 3>() = m * Eigen::Matrix3d::Identity();
  mm.topRightCorner<3, 3>() = -m * rx;
  mm.bottomLeftCorner<3, 3>() = m * rx;
  mm.bottomRightCorner<3, 3>() = j - m * rx * rx;
  return mm;
}

int nearest_node(const Eigen::Matrix3Xd& nodes, double y_m) {
  Eigen::Index best = 0;
  (nodes.row(1).array() - y_m).abs().minCoeff(&best);
  return static_cast<int>(best);
}

}  // namespace

Eigen::Matrix3d element_frame(const Eigen::Vector3d& a_b_m, const Eigen::Vector3d& b_b_m) {
  const Eigen::Vector3d e1 = (b_b_m - a_b_m).normalized();
  // Aft is the chordwise reference of a spanwise beam; a beam along x would use down instead.
  const Eigen::Vector3d ref =
      std::abs(e1.x()) < 0.9 ? Eigen::Vector3d(-1.0, 0.0, 0.0) : Eigen::Vector3d(0.0, 0.0, 1.0);
  const Eigen::Vector3d e2 = (ref - ref.dot(e1) * e1).normalized();
  Eigen::Matrix3d frame;
  frame.row(0) = e1;
  frame.row(1) = e2;
  frame.row(2) = e1.cross(e2);
  return frame;
}

Eigen::Matrix<double, 6, 12> element_interpolation(const Eigen::Vector3d& a_b_m,
                                                   const Eigen::Vector3d& b_b_m, double xi) {
  const Eigen::Matrix3d frame = element_frame(a_b_m, b_b_m);
  const double h = (b_b_m - a_b_m).norm();
  Matrix6d back = Matrix6d::Zero();
  back.topLeftCorner<3, 3>() = frame.transpose();
  back.bottomRightCorner<3, 3>() = frame.transpose();
  return back * local_shape(xi, h) * element_rotation(frame);
}

BeamFeModel assemble_beam(const BeamStructure& beam, const std::string& file) {
  HALE_DEMAND(beam.stations.size() >= 2 && beam.elements_per_half_wing >= 1,
              "beam needs two stations and one element (checked on loading)");
  const auto& st = beam.stations;
  const int per_side = beam.elements_per_half_wing;
  std::vector<double> ys;
  const double y0 = st.front().y_m;
  const double y1 = st.back().y_m;
  if (beam.symmetric)
    for (int i = per_side; i >= 1; --i) ys.push_back(-(y0 + (y1 - y0) * i / per_side));
  for (int i = 0; i <= per_side; ++i) ys.push_back(y0 + (y1 - y0) * i / per_side);

  BeamFeModel fe;
  fe.file = file;
  fe.mirrored = beam.symmetric;
  const auto n = static_cast<Eigen::Index>(ys.size());
  fe.node_positions_b_m.resize(3, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double y = ys[static_cast<std::size_t>(i)];
    const BeamStation s = section_at(st, std::abs(y));
    fe.node_positions_b_m.col(i) << s.elastic_axis_x_m, y, s.elastic_axis_z_m;
  }
  fe.centre_node = nearest_node(fe.node_positions_b_m, 0.0);

  const Eigen::Index dofs = 6 * n;
  fe.mass = Eigen::MatrixXd::Zero(dofs, dofs);
  fe.stiffness = Eigen::MatrixXd::Zero(dofs, dofs);
  for (Eigen::Index e = 0; e + 1 < n; ++e) {
    const Eigen::Vector3d a = fe.node_positions_b_m.col(e);
    const Eigen::Vector3d b = fe.node_positions_b_m.col(e + 1);
    const double h = (b - a).norm();
    const Matrix12d t = element_rotation(element_frame(a, b));
    Matrix12d m_local = Matrix12d::Zero();
    std::array<Matrix12d, 4> k_local;
    for (auto& k : k_local) k.setZero();
    for (std::size_t g = 0; g < detail::kGaussXi.size(); ++g) {
      const double xi = detail::kGaussXi[g];
      const double w = detail::kGaussW[g] * h;
      const BeamStation s = section_at(st, std::abs(a.y() + xi * (b.y() - a.y())));
      const Eigen::Matrix<double, 6, 12> nn = local_shape(xi, h);
      const Eigen::Matrix<double, 4, 12> bb = local_strain(xi, h);
      m_local += w * nn.transpose() * section_mass(s) * nn;
      const std::array<double, 4> rigidity = {s.ea_n, s.gj_nm2, s.ei_flap_nm2, s.ei_lag_nm2};
      for (int k = 0; k < 4; ++k)
        k_local[static_cast<std::size_t>(k)] +=
            w * rigidity[static_cast<std::size_t>(k)] * bb.row(k).transpose() * bb.row(k);
    }
    fe.mass.block<12, 12>(6 * e, 6 * e) += t.transpose() * m_local * t;
    auto& by_kind = fe.element_stiffness_by_kind.emplace_back();
    for (std::size_t k = 0; k < 4; ++k) {
      by_kind[k] = t.transpose() * k_local[k] * t;
      fe.stiffness.block<12, 12>(6 * e, 6 * e) += by_kind[k];
    }
  }

  for (const LumpedMass& lm : beam.lumped_masses) {
    const int node = nearest_node(fe.node_positions_b_m, lm.attach_y_m);
    const Eigen::Vector3d r = lm.position_b_m - fe.node_positions_b_m.col(node);
    fe.mass.block<6, 6>(6 * node, 6 * node) += rigid_mass(lm.mass_kg, r, lm.inertia_cg_kgm2);
  }
  if (beam.support == BeamSupport::cantilever)
    fe.clamped_nodes.push_back(nearest_node(fe.node_positions_b_m, y0));
  return fe;
}

Eigen::MatrixXd rigid_body_modes(const Eigen::Matrix3Xd& node_positions_b_m,
                                 const Eigen::Vector3d& about_b_m) {
  const Eigen::Index n = node_positions_b_m.cols();
  Eigen::MatrixXd phi = Eigen::MatrixXd::Zero(6 * n, 6);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Vector3d r = node_positions_b_m.col(i) - about_b_m;
    phi.block<3, 3>(6 * i, 0).setIdentity();
    phi.block<3, 3>(6 * i, 3) = -skew(r);  // u = theta x r = -[r]x theta
    phi.block<3, 3>(6 * i + 3, 3).setIdentity();
  }
  return phi;
}

MassProperties mass_properties(const BeamFeModel& fe) {
  const Eigen::MatrixXd phi = rigid_body_modes(fe.node_positions_b_m, Eigen::Vector3d::Zero());
  const Eigen::MatrixXd mrr = phi.transpose() * fe.mass * phi;
  MassProperties p;
  p.mass_kg = mrr(0, 0);
  // Upper-right block is -m [c]x for a CG at c.
  const Eigen::Matrix3d b = mrr.block<3, 3>(0, 3);
  p.cg_b_m =
      Eigen::Vector3d(b(1, 2) - b(2, 1), b(2, 0) - b(0, 2), b(0, 1) - b(1, 0)) / (2.0 * p.mass_kg);
  const Eigen::Matrix3d j_origin = mrr.block<3, 3>(3, 3);
  const Eigen::Matrix3d cx = skew(p.cg_b_m);
  p.inertia_cg_kgm2 = j_origin + p.mass_kg * cx * cx;
  p.inertia_cg_kgm2 = 0.5 * (p.inertia_cg_kgm2 + p.inertia_cg_kgm2.transpose()).eval();
  return p;
}

std::array<double, 4> strain_energy_fractions(const BeamFeModel& fe, const Eigen::VectorXd& shape) {
  std::array<double, 4> e{};
  double total = 0.0;
  for (std::size_t k = 0; k < 4; ++k) {
    for (std::size_t el = 0; el < fe.element_stiffness_by_kind.size(); ++el) {
      const auto q = shape.segment<12>(6 * static_cast<Eigen::Index>(el));
      e[k] += q.dot(fe.element_stiffness_by_kind[el][k] * q);
    }
    e[k] = std::max(0.0, e[k]);
    total += e[k];
  }
  if (total > 0.0)
    for (auto& v : e) v /= total;
  return e;
}

double symmetric_fraction(const BeamFeModel& fe, const Eigen::VectorXd& shape) {
  if (!fe.mirrored) return 1.0;
  const Eigen::Index n = fe.node_positions_b_m.cols();
  // Mirror image about the x-z plane: uy, thx, thz change sign (rotations are pseudo-vectors).
  const std::array<double, 6> sign = {1.0, -1.0, 1.0, -1.0, 1.0, -1.0};
  Eigen::VectorXd mirrored(shape.size());
  for (Eigen::Index i = 0; i < n; ++i)
    for (int k = 0; k < 6; ++k)
      mirrored(6 * i + k) = sign[static_cast<std::size_t>(k)] * shape(6 * (n - 1 - i) + k);
  const Eigen::VectorXd sym = 0.5 * (shape + mirrored);
  const Eigen::VectorXd anti = 0.5 * (shape - mirrored);
  const double es = sym.dot(fe.mass * sym);
  const double ea = anti.dot(fe.mass * anti);
  return es / (es + ea);
}

BeamModes solve_modes(const BeamFeModel& fe, int mode_count) {
  const Eigen::Index dofs = fe.mass.rows();
  std::vector<Eigen::Index> free_dofs;
  for (Eigen::Index d = 0; d < dofs; ++d) {
    const int node = static_cast<int>(d / 6);
    if (std::find(fe.clamped_nodes.begin(), fe.clamped_nodes.end(), node) == fe.clamped_nodes.end())
      free_dofs.push_back(d);
  }
  const auto nf = static_cast<Eigen::Index>(free_dofs.size());
  Eigen::MatrixXd k(nf, nf);
  Eigen::MatrixXd m(nf, nf);
  for (Eigen::Index i = 0; i < nf; ++i)
    for (Eigen::Index j = 0; j < nf; ++j) {
      k(i, j) = fe.stiffness(free_dofs[i], free_dofs[j]);
      m(i, j) = fe.mass(free_dofs[i], free_dofs[j]);
    }
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> eig(
      k, m, Eigen::ComputeEigenvectors | Eigen::Ax_lBx);
  if (eig.info() != Eigen::Success)
    throw InputError(fe.file, "beam", "",
                     "a positive definite mass matrix (every station needs mass and torsional "
                     "inertia > 0)");
  const Eigen::VectorXd lambda = eig.eigenvalues();
  const bool free_free = fe.clamped_nodes.empty();

  BeamModes out;
  Eigen::Index first = 0;
  if (free_free) {
    // Round-off leaves the rigid eigenvalues at about eps * lambda_max; 1e-10 of it separates them
    // from any elastic mode of a realistic structure.
    const double threshold = 1e-10 * lambda.cwiseAbs().maxCoeff();
    const Eigen::Index rigid = (lambda.array().abs() < threshold).count();
    out.rigid_frequencies_hz =
        lambda.head(std::min<Eigen::Index>(rigid, 6)).cwiseAbs().cwiseSqrt() /
        (2.0 * std::numbers::pi);
    if (rigid != 6 || (lambda.head(6).array().abs() >= threshold).any())
      throw InputError(fe.file, "beam", std::to_string(rigid) + " rigid-body modes",
                       "exactly 6 near-zero frequencies for a free-free structure (a mechanism "
                       "or extreme stiffness ratios give more)");
    first = 6;
  }
  if (mode_count < 1 || first + mode_count > nf)
    throw InputError(
        fe.file, "modes.count", std::to_string(mode_count),
        "between 1 and " + std::to_string(nf - first) + " (the elastic modes of this mesh)");

  const Eigen::Index kept = mode_count;
  out.omega_rad_s = lambda.segment(first, kept).cwiseMax(0.0).cwiseSqrt();
  out.shapes = Eigen::MatrixXd::Zero(dofs, kept);
  for (Eigen::Index i = 0; i < nf; ++i)
    out.shapes.row(free_dofs[i]) = eig.eigenvectors().row(i).segment(first, kept);

  if (free_free) {
    // Mean axes: elastic modes are M-orthogonal to the rigid ones. The solver gives this to
    // eps * lambda_max / lambda_1; projecting out the exact rigid motions makes it round-off clean.
    const MassProperties props = mass_properties(fe);
    const Eigen::MatrixXd phi_r = rigid_body_modes(fe.node_positions_b_m, props.cg_b_m);
    const Eigen::MatrixXd m_phi_r = fe.mass * phi_r;
    const Eigen::MatrixXd g = phi_r.transpose() * m_phi_r;
    const Eigen::LLT<Eigen::MatrixXd> g_llt(g);
    for (Eigen::Index j = 0; j < kept; ++j) {
      const Eigen::VectorXd c = g_llt.solve(m_phi_r.transpose() * out.shapes.col(j));
      out.rigid_content_removed = std::max(out.rigid_content_removed, std::sqrt(c.dot(g * c)));
      out.shapes.col(j) -= phi_r * c;
    }
  }
  for (Eigen::Index j = 0; j < kept; ++j) {
    auto col = out.shapes.col(j);
    col /= std::sqrt(col.dot(fe.mass * col));
    // Deterministic sign: the largest translation on the right half (y >= 0) is positive.
    double largest = 0.0;
    for (Eigen::Index i = 0; i < fe.node_positions_b_m.cols(); ++i) {
      if (fe.node_positions_b_m(1, i) < 0.0) continue;
      for (int c = 0; c < 3; ++c)
        if (std::abs(col(6 * i + c)) > std::abs(largest) * (1.0 + 1e-9)) largest = col(6 * i + c);
    }
    if (largest < 0.0) col = -col;
  }

  // Labels: symmetry by kinetic energy, kind by the dominant strain energy.
  const std::array<const char*, 4> kind_name = {"axial", "torsion", "bending", "in-plane"};
  std::map<std::string, int> counts;
  for (Eigen::Index j = 0; j < kept; ++j) {
    const Eigen::VectorXd shape = out.shapes.col(j);
    const auto fractions = strain_energy_fractions(fe, shape);
    const auto kind = static_cast<std::size_t>(
        std::max_element(fractions.begin(), fractions.end()) - fractions.begin());
    std::string name = kind_name[kind];
    if (fe.mirrored) name = (symmetric_fraction(fe, shape) >= 0.5 ? "sym " : "antisym ") + name;
    out.labels.push_back(name + " " + std::to_string(++counts[name]));
  }
  return out;
}

Eigen::VectorXd static_deflection(const BeamFeModel& fe, const Eigen::VectorXd& load) {
  const Eigen::Index dofs = fe.stiffness.rows();
  HALE_DEMAND(load.size() == dofs, "static load size matches the model");
  if (!fe.clamped_nodes.empty()) {
    std::vector<Eigen::Index> free_dofs;
    for (Eigen::Index d = 0; d < dofs; ++d)
      if (std::find(fe.clamped_nodes.begin(), fe.clamped_nodes.end(), static_cast<int>(d / 6)) ==
          fe.clamped_nodes.end())
        free_dofs.push_back(d);
    const auto nf = static_cast<Eigen::Index>(free_dofs.size());
    Eigen::MatrixXd k(nf, nf);
    Eigen::VectorXd f(nf);
    for (Eigen::Index i = 0; i < nf; ++i) {
      f(i) = load(free_dofs[i]);
      for (Eigen::Index j = 0; j < nf; ++j) k(i, j) = fe.stiffness(free_dofs[i], free_dofs[j]);
    }
    const Eigen::VectorXd u_free = k.ldlt().solve(f);
    Eigen::VectorXd u = Eigen::VectorXd::Zero(dofs);
    for (Eigen::Index i = 0; i < nf; ++i) u(free_dofs[i]) = u_free(i);
    return u;
  }
  // [K  M Phi_r; Phi_r^T M  0] [u; a_r] = [f; 0]: a_r are the rigid-body accelerations.
  const MassProperties props = mass_properties(fe);
  const Eigen::MatrixXd m_phi_r = fe.mass * rigid_body_modes(fe.node_positions_b_m, props.cg_b_m);
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(dofs + 6, dofs + 6);
  a.topLeftCorner(dofs, dofs) = fe.stiffness;
  a.topRightCorner(dofs, 6) = m_phi_r;
  a.bottomLeftCorner(6, dofs) = m_phi_r.transpose();
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(dofs + 6);
  rhs.head(dofs) = load;
  return a.partialPivLu().solve(rhs).head(dofs);
}

ModalModel make_modal_model(const BeamFeModel& fe, const BeamModes& modes,
                            const std::vector<double>& damping_ratios) {
  const Eigen::Index kept = modes.omega_rad_s.size();
  HALE_DEMAND(static_cast<Eigen::Index>(damping_ratios.size()) == kept,
              "one damping ratio per kept mode (checked on loading)");
  ModalModelData d;
  d.frequencies_hz = modes.omega_rad_s / (2.0 * std::numbers::pi);
  d.damping_ratios = Eigen::Map<const Eigen::VectorXd>(damping_ratios.data(), kept);
  d.mass_ff = Eigen::MatrixXd::Identity(kept, kept);
  d.stiffness_ff = modes.omega_rad_s.array().square().matrix().asDiagonal();
  d.damping_ff = (2.0 * d.damping_ratios.array() * modes.omega_rad_s.array()).matrix().asDiagonal();
  d.labels = modes.labels;
  d.node_positions_b_m = fe.node_positions_b_m;
  d.node_shapes = modes.shapes;
  // Row-sum lumping of the z-translation: exact total mass, node shares for load recovery.
  const Eigen::Index n = fe.node_positions_b_m.cols();
  const Eigen::VectorXd heave =
      fe.mass * rigid_body_modes(fe.node_positions_b_m, Eigen::Vector3d::Zero()).col(2);
  d.node_masses_kg.resize(n);
  for (Eigen::Index i = 0; i < n; ++i) d.node_masses_kg(i) = heave(6 * i + 2);
  d.mass_properties = mass_properties(fe);
  d.centre_node = fe.centre_node;
  return ModalModel(std::move(d));
}

}  // namespace hale::models
