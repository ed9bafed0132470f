#include "models/modal_model.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <map>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "common/csv.hpp"
#include "common/error.hpp"
#include "models/beam_fe.hpp"

namespace hale::models {
namespace {

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d s;
  s << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return s;
}

// Carries axis motion (6 x modes) to a point at lever r: u_p = u + theta x r.
ModeShapeAtPoint lever(const Eigen::MatrixXd& axis, const Eigen::Vector3d& r) {
  ModeShapeAtPoint s;
  s.translation = axis.topRows(3) - skew(r) * axis.bottomRows(3);
  s.rotation = axis.bottomRows(3);
  return s;
}

std::string num(double v) {
  std::ostringstream s;
  s << std::setprecision(17) << v + 0.0;  // + 0.0: no "-0"
  return s.str();
}

bool is_symmetric(const Eigen::MatrixXd& a) {
  const double scale = std::max(a.cwiseAbs().maxCoeff(), 1e-300);
  return (a - a.transpose()).cwiseAbs().maxCoeff() <= 1e-9 * scale;
}

// Smallest eigenvalue relative to the largest magnitude (>= -1e-9 means positive semi-definite).
double relative_min_eigenvalue(const Eigen::MatrixXd& a) {
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(a, Eigen::EigenvaluesOnly);
  const double scale = std::max(eig.eigenvalues().cwiseAbs().maxCoeff(), 1e-300);
  return eig.eigenvalues().minCoeff() / scale;
}

// A square matrix CSV (one column per modal coordinate).
Eigen::MatrixXd read_square(const YamlMap& modal, const std::string& key) {
  const std::string path = modal.file_path(key);
  const CsvTable t = read_csv(path);
  if (t.values.rows() != t.values.cols() || t.values.rows() == 0)
    throw InputError(
        path, modal.key_path(key),
        std::to_string(t.values.rows()) + " rows x " + std::to_string(t.values.cols()) + " columns",
        "a square matrix, one row and one column per mode");
  return t.values;
}

int integer_cell(double v, const std::string& file, const std::string& column, int row) {
  if (v != std::round(v) || std::abs(v) > 1e9)
    throw InputError(file, column + " (data row " + std::to_string(row + 1) + ")", num(v),
                     "an integer");
  return static_cast<int>(v);
}

Eigen::Matrix3d inertia_tensor(double ixx, double iyy, double izz, double ixy, double ixz,
                               double iyz) {
  Eigen::Matrix3d j;
  j << ixx, -ixy, -ixz, -ixy, iyy, -iyz, -ixz, -iyz, izz;
  return j;
}

}  // namespace

Eigen::VectorXd ModeShapeAtPoint::modal_force(const Eigen::Vector3d& force_b_n,
                                              const Eigen::Vector3d& moment_b_nm) const {
  return translation.transpose() * force_b_n + rotation.transpose() * moment_b_nm;
}

ModalModel::ModalModel(ModalModelData data) : data_(std::move(data)) {
  const Eigen::Index n = data_.frequencies_hz.size();
  const Eigen::Index nodes = data_.node_positions_b_m.cols();
  HALE_DEMAND(n >= 1, "a modal model has at least one mode");
  HALE_DEMAND(data_.damping_ratios.size() == n, "one damping ratio per mode");
  HALE_DEMAND(data_.mass_ff.rows() == n && data_.mass_ff.cols() == n, "M_ff is modes x modes");
  HALE_DEMAND(data_.stiffness_ff.rows() == n && data_.stiffness_ff.cols() == n,
              "K_ff is modes x modes");
  HALE_DEMAND(data_.damping_ff.rows() == n && data_.damping_ff.cols() == n,
              "D_ff is modes x modes");
  HALE_DEMAND(static_cast<Eigen::Index>(data_.labels.size()) == n, "one label per mode");
  HALE_DEMAND(nodes >= 1, "a modal model has at least one node");
  HALE_DEMAND(data_.node_shapes.rows() == 6 * nodes && data_.node_shapes.cols() == n,
              "node shapes are 6 nodes x modes");
  HALE_DEMAND(data_.node_masses_kg.size() == nodes, "one mass per node");
  HALE_DEMAND(data_.centre_node >= 0 && data_.centre_node < nodes, "centre node on the grid");
  for (Eigen::Index i = 1; i < nodes; ++i)
    HALE_DEMAND(data_.node_positions_b_m(1, i) > data_.node_positions_b_m(1, i - 1),
                "grid y strictly increasing");
}

ModeShapeAtPoint ModalModel::node_shape(int node) const {
  HALE_DEMAND(node >= 0 && node < node_count(), "node index on the grid");
  ModeShapeAtPoint s;
  s.translation = data_.node_shapes.middleRows(6 * node, 3);
  s.rotation = data_.node_shapes.middleRows(6 * node + 3, 3);
  return s;
}

namespace {
// Segment index and fraction for station y; throws outside the grid (with a 1e-9 relative margin).
std::pair<Eigen::Index, double> locate(const Eigen::Matrix3Xd& nodes, double y_m) {
  const Eigen::Index n = nodes.cols();
  if (n < 2) throw std::out_of_range("modal model: a beam-line grid needs two nodes");
  const double lo = nodes(1, 0);
  const double hi = nodes(1, n - 1);
  const double margin = 1e-9 * std::max(1.0, hi - lo);
  if (!(y_m >= lo - margin && y_m <= hi + margin))
    throw std::out_of_range("modal model: station y = " + num(y_m) + " m is outside the grid [" +
                            num(lo) + ", " + num(hi) + "] m");
  const double y = std::clamp(y_m, lo, hi);
  Eigen::Index e = 0;
  while (e + 2 < n && y > nodes(1, e + 1)) ++e;
  return {e, (y - nodes(1, e)) / (nodes(1, e + 1) - nodes(1, e))};
}
}  // namespace

Eigen::Vector3d ModalModel::axis_position_b_m(double y_m) const {
  const auto [e, xi] = locate(data_.node_positions_b_m, y_m);
  return (1.0 - xi) * data_.node_positions_b_m.col(e) + xi * data_.node_positions_b_m.col(e + 1);
}

ModeShapeAtPoint ModalModel::shape_on_beam(double y_m, const Eigen::Vector3d& point_b_m) const {
  const auto [e, xi] = locate(data_.node_positions_b_m, y_m);
  const Eigen::Vector3d a = data_.node_positions_b_m.col(e);
  const Eigen::Vector3d b = data_.node_positions_b_m.col(e + 1);
  const Eigen::MatrixXd axis =
      element_interpolation(a, b, xi) * data_.node_shapes.middleRows(6 * e, 12);
  return lever(axis, point_b_m - ((1.0 - xi) * a + xi * b));
}

ModeShapeAtPoint ModalModel::shape_at_node_rigid(int node, const Eigen::Vector3d& point_b_m) const {
  HALE_DEMAND(node >= 0 && node < node_count(), "node index on the grid");
  return lever(data_.node_shapes.middleRows(6 * node, 6),
               point_b_m - data_.node_positions_b_m.col(node));
}

ModalModel ModalModel::scaled(double stiffness_factor, double damping_factor) const {
  if (!(stiffness_factor > 0.0) || !std::isfinite(stiffness_factor))
    throw InputError("", "stiffness_factor", num(stiffness_factor), "a finite number > 0");
  if (!(damping_factor >= 0.0) || !std::isfinite(damping_factor))
    throw InputError("", "damping_factor", num(damping_factor), "a finite number >= 0");
  ModalModelData d = data_;
  const double root = std::sqrt(stiffness_factor);
  d.stiffness_ff *= stiffness_factor;
  d.frequencies_hz *= root;
  d.damping_ratios *= damping_factor;
  d.damping_ff *= damping_factor * root;
  return ModalModel(std::move(d));
}

ModalModel read_modal_import(const YamlMap& modal) {
  modal.allow_only({"grid", "shapes", "mass_matrix", "stiffness_matrix", "damping_matrix",
                    "damping_ratio", "labels", "mass_properties"});
  if (modal.has("damping_matrix") == modal.has("damping_ratio"))
    modal.fail("damping_matrix", modal.has("damping_matrix") ? "both given" : "<missing>",
               "exactly one of damping_matrix (CSV) or damping_ratio (number or list)");
  ModalModelData d;
  d.mass_ff = read_square(modal, "mass_matrix");
  d.stiffness_ff = read_square(modal, "stiffness_matrix");
  const Eigen::Index n = d.mass_ff.rows();
  if (d.stiffness_ff.rows() != n)
    throw InputError(modal.file_path("stiffness_matrix"), modal.key_path("stiffness_matrix"),
                     std::to_string(d.stiffness_ff.rows()) + " modes",
                     std::to_string(n) + " modes as in the mass matrix");
  if (!is_symmetric(d.mass_ff) || d.mass_ff.llt().info() != Eigen::Success)
    throw InputError(modal.file_path("mass_matrix"), modal.key_path("mass_matrix"), "",
                     "a symmetric positive definite mass matrix");
  if (!is_symmetric(d.stiffness_ff) || relative_min_eigenvalue(d.stiffness_ff) < -1e-9)
    throw InputError(modal.file_path("stiffness_matrix"), modal.key_path("stiffness_matrix"), "",
                     "a symmetric positive semi-definite stiffness matrix");

  // Natural frequencies and mass-normalised eigenvectors of (K_ff, M_ff).
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> eig(
      d.stiffness_ff, d.mass_ff, Eigen::ComputeEigenvectors | Eigen::Ax_lBx);
  const Eigen::VectorXd omega = eig.eigenvalues().cwiseMax(0.0).cwiseSqrt();
  d.frequencies_hz = omega / (2.0 * std::numbers::pi);

  if (modal.has("damping_matrix")) {
    d.damping_ff = read_square(modal, "damping_matrix");
    if (d.damping_ff.rows() != n || !is_symmetric(d.damping_ff) ||
        relative_min_eigenvalue(d.damping_ff) < -1e-9)
      throw InputError(modal.file_path("damping_matrix"), modal.key_path("damping_matrix"), "",
                       "a symmetric positive semi-definite " + std::to_string(n) + " x " +
                           std::to_string(n) + " matrix");
    // Modal damping ratio of each eigenmode (exact when D is diagonal in the modes).
    d.damping_ratios.resize(n);
    for (Eigen::Index i = 0; i < n; ++i) {
      const Eigen::VectorXd phi = eig.eigenvectors().col(i);
      d.damping_ratios(i) = omega(i) > 0.0 ? phi.dot(d.damping_ff * phi) / (2.0 * omega(i)) : 0.0;
    }
  } else {
    std::vector<double> zeta;
    if (modal.node()["damping_ratio"].IsSequence())
      zeta = modal.numbers("damping_ratio");
    else
      zeta.assign(static_cast<std::size_t>(n), modal.number("damping_ratio"));
    if (static_cast<Eigen::Index>(zeta.size()) != n)
      modal.fail("damping_ratio", std::to_string(zeta.size()) + " values",
                 "one value or " + std::to_string(n) + " (one per mode)");
    for (double z : zeta)
      if (!(z >= 0.0 && z < 1.0)) modal.fail("damping_ratio", num(z), "ratios in [0, 1)");
    d.damping_ratios = Eigen::Map<const Eigen::VectorXd>(zeta.data(), n);
    // D = M Phi diag(2 zeta omega) Phi^T M gives each eigenmode exactly its ratio.
    const Eigen::MatrixXd m_phi = d.mass_ff * eig.eigenvectors();
    d.damping_ff = m_phi * (2.0 * d.damping_ratios.array() * omega.array()).matrix().asDiagonal() *
                   m_phi.transpose();
  }

  // Grid: a beam line ordered by y, with lumped masses for the mass properties.
  const std::string grid_file = modal.file_path("grid");
  const CsvTable grid = read_csv(grid_file);
  grid.allow_only(grid_file, {"node", "x_m", "y_m", "z_m", "mass_kg"});
  const Eigen::Index nodes = grid.values.rows();
  if (nodes < 2)
    throw InputError(grid_file, modal.key_path("grid"), std::to_string(nodes) + " grid points",
                     "at least 2 grid points along the beam line");
  const Eigen::VectorXd ids = grid.col("node", grid_file);
  d.node_positions_b_m.resize(3, nodes);
  d.node_positions_b_m.row(0) = grid.col("x_m", grid_file).transpose();
  d.node_positions_b_m.row(1) = grid.col("y_m", grid_file).transpose();
  d.node_positions_b_m.row(2) = grid.col("z_m", grid_file).transpose();
  d.node_masses_kg = grid.col("mass_kg", grid_file);
  std::map<int, Eigen::Index> index_of;
  for (Eigen::Index i = 0; i < nodes; ++i) {
    const int id = integer_cell(ids(i), grid_file, "node", static_cast<int>(i));
    if (!index_of.emplace(id, i).second)
      throw InputError(grid_file, "node (data row " + std::to_string(i + 1) + ")",
                       std::to_string(id), "a node id not used before");
    if (i > 0 && !(d.node_positions_b_m(1, i) > d.node_positions_b_m(1, i - 1)))
      throw InputError(grid_file, "y_m (data row " + std::to_string(i + 1) + ")",
                       num(d.node_positions_b_m(1, i)),
                       "y strictly increasing along the beam line");
    if (!(d.node_masses_kg(i) >= 0.0))
      throw InputError(grid_file, "mass_kg (data row " + std::to_string(i + 1) + ")",
                       num(d.node_masses_kg(i)), "a mass >= 0");
  }
  Eigen::Index centre = 0;
  d.node_positions_b_m.row(1).cwiseAbs().minCoeff(&centre);
  d.centre_node = static_cast<int>(centre);

  // Shapes: one row per (node, mode).
  const std::string shapes_file = modal.file_path("shapes");
  const CsvTable shapes = read_csv(shapes_file);
  shapes.allow_only(shapes_file, {"node", "mode", "ux", "uy", "uz", "rx", "ry", "rz"});
  const std::array<const char*, 6> comp = {"ux", "uy", "uz", "rx", "ry", "rz"};
  std::array<int, 6> col{};
  for (std::size_t k = 0; k < 6; ++k) col[k] = shapes.column(comp[k], shapes_file);
  const int node_col = shapes.column("node", shapes_file);
  const int mode_col = shapes.column("mode", shapes_file);
  d.node_shapes = Eigen::MatrixXd::Zero(6 * nodes, n);
  Eigen::MatrixXi seen = Eigen::MatrixXi::Zero(nodes, n);
  for (Eigen::Index r = 0; r < shapes.values.rows(); ++r) {
    const int row = static_cast<int>(r);
    const int id = integer_cell(shapes.values(r, node_col), shapes_file, "node", row);
    const int mode = integer_cell(shapes.values(r, mode_col), shapes_file, "mode", row);
    const auto it = index_of.find(id);
    if (it == index_of.end())
      throw InputError(shapes_file, "node (data row " + std::to_string(r + 1) + ")",
                       std::to_string(id), "a node id of " + grid_file);
    if (mode < 1 || mode > n)
      throw InputError(shapes_file, "mode (data row " + std::to_string(r + 1) + ")",
                       std::to_string(mode), "a mode number in 1.." + std::to_string(n));
    if (seen(it->second, mode - 1)++)
      throw InputError(shapes_file, "node, mode (data row " + std::to_string(r + 1) + ")",
                       std::to_string(id) + ", " + std::to_string(mode), "each pair once");
    for (std::size_t k = 0; k < 6; ++k)
      d.node_shapes(6 * it->second + static_cast<Eigen::Index>(k), mode - 1) =
          shapes.values(r, col[k]);
  }
  if ((seen.array() == 0).any())
    throw InputError(shapes_file, modal.key_path("shapes"),
                     std::to_string((seen.array() == 0).count()) + " (node, mode) pairs missing",
                     "a row for every grid node and every mode");

  if (modal.has("labels")) {
    const YAML::Node list = modal.node()["labels"];
    if (!list.IsSequence() || static_cast<Eigen::Index>(list.size()) != n)
      modal.fail("labels", list.IsSequence() ? std::to_string(list.size()) + " labels" : "",
                 "a list of " + std::to_string(n) + " labels");
    for (std::size_t i = 0; i < list.size(); ++i) {
      if (!list[i].IsScalar())
        modal.fail("labels." + std::to_string(i), "<list or map>", "a label (a word)");
      d.labels.push_back(list[i].Scalar());
    }
  } else {
    for (Eigen::Index i = 0; i < n; ++i) d.labels.push_back("mode " + std::to_string(i + 1));
  }

  // Mass properties: given by the external model's weight summary, or from the grid masses.
  if (modal.has("mass_properties")) {
    const YamlMap mp = modal.map("mass_properties");
    mp.allow_only({"mass_kg", "cg_b_m", "ixx_kgm2", "iyy_kgm2", "izz_kgm2", "ixy_kgm2", "ixz_kgm2",
                   "iyz_kgm2"});
    // The ranges of a beam structure's masses (structure_definition.cpp).
    constexpr double kMaxMassKg = 1e6;
    constexpr double kMaxInertiaKgm2 = 1e10;
    d.mass_properties.mass_kg = mp.positive_at_most("mass_kg", kMaxMassKg);
    const auto cg = mp.numbers("cg_b_m");
    if (cg.size() != 3) mp.fail("cg_b_m", std::to_string(cg.size()) + " values", "[x, y, z]");
    d.mass_properties.cg_b_m = Eigen::Vector3d(cg[0], cg[1], cg[2]);
    d.mass_properties.inertia_cg_kgm2 =
        inertia_tensor(mp.number_in("ixx_kgm2", 0.0, kMaxInertiaKgm2),
                       mp.number_in("iyy_kgm2", 0.0, kMaxInertiaKgm2),
                       mp.number_in("izz_kgm2", 0.0, kMaxInertiaKgm2), mp.number("ixy_kgm2", 0.0),
                       mp.number("ixz_kgm2", 0.0), mp.number("iyz_kgm2", 0.0));
    if (relative_min_eigenvalue(d.mass_properties.inertia_cg_kgm2) < -1e-12)
      mp.fail("ixx_kgm2", "", "an inertia tensor that is positive semi-definite");
  } else {
    MassProperties& p = d.mass_properties;
    p.mass_kg = d.node_masses_kg.sum();
    if (!(p.mass_kg > 0.0))
      throw InputError(grid_file, "mass_kg", num(p.mass_kg), "a total grid mass > 0");
    p.cg_b_m = d.node_positions_b_m * d.node_masses_kg / p.mass_kg;
    for (Eigen::Index i = 0; i < nodes; ++i) {
      const Eigen::Vector3d r = d.node_positions_b_m.col(i) - p.cg_b_m;
      p.inertia_cg_kgm2 +=
          d.node_masses_kg(i) * (r.squaredNorm() * Eigen::Matrix3d::Identity() - r * r.transpose());
    }
  }
  return ModalModel(std::move(d));
}

void write_modal_import(const ModalModel& model, const std::string& folder) {
  const std::string dir = folder.empty() || folder.back() == '/' ? folder : folder + "/";
  const ModalModelData& d = model.data();
  const Eigen::Index n = model.mode_count();
  const Eigen::Index nodes = model.node_count();
  std::vector<std::string> mode_columns;
  for (Eigen::Index i = 0; i < n; ++i) mode_columns.push_back("mode_" + std::to_string(i + 1));
  write_csv_file(dir + "mass_matrix.csv", mode_columns, d.mass_ff);
  write_csv_file(dir + "stiffness_matrix.csv", mode_columns, d.stiffness_ff);
  write_csv_file(dir + "damping_matrix.csv", mode_columns, d.damping_ff);

  Eigen::MatrixXd grid(nodes, 5);
  for (Eigen::Index i = 0; i < nodes; ++i)
    grid.row(i) << static_cast<double>(i), d.node_positions_b_m(0, i), d.node_positions_b_m(1, i),
        d.node_positions_b_m(2, i), d.node_masses_kg(i);
  write_csv_file(dir + "grid.csv", {"node", "x_m", "y_m", "z_m", "mass_kg"}, grid);

  Eigen::MatrixXd shapes(nodes * n, 8);
  for (Eigen::Index i = 0; i < nodes; ++i)
    for (Eigen::Index j = 0; j < n; ++j) {
      shapes(i * n + j, 0) = static_cast<double>(i);
      shapes(i * n + j, 1) = static_cast<double>(j + 1);
      shapes.block<1, 6>(i * n + j, 2) = d.node_shapes.block(6 * i, j, 6, 1).transpose();
    }
  write_csv_file(dir + "shapes.csv", {"node", "mode", "ux", "uy", "uz", "rx", "ry", "rz"}, shapes);

  const MassProperties& p = d.mass_properties;
  const Eigen::Matrix3d& j = p.inertia_cg_kgm2;
  std::ostringstream y;
  y << "# Modal structure in the import format (docs/aircraft-format-structure.md).\n"
    << "type: modal\nmodal:\n"
    << "  grid: grid.csv\n  shapes: shapes.csv\n  mass_matrix: mass_matrix.csv\n"
    << "  stiffness_matrix: stiffness_matrix.csv\n  damping_matrix: damping_matrix.csv\n"
    << "  labels: [";
  for (Eigen::Index i = 0; i < n; ++i)
    y << (i ? ", " : "") << '"' << d.labels[static_cast<std::size_t>(i)] << '"';
  y << "]\n  mass_properties:\n"
    << "    mass_kg: " << num(p.mass_kg) << "\n"
    << "    cg_b_m: [" << num(p.cg_b_m.x()) << ", " << num(p.cg_b_m.y()) << ", "
    << num(p.cg_b_m.z()) << "]\n"
    << "    ixx_kgm2: " << num(j(0, 0)) << "\n    iyy_kgm2: " << num(j(1, 1))
    << "\n    izz_kgm2: " << num(j(2, 2)) << "\n    ixy_kgm2: " << num(-j(0, 1))
    << "\n    ixz_kgm2: " << num(-j(0, 2)) << "\n    iyz_kgm2: " << num(-j(1, 2)) << "\n";
  write_text_file(dir + "structure.yaml", y.str());
}

}  // namespace hale::models
