#include "problems/mujoco_twin.h"

#include <glog/logging.h>
#include <mujoco/mujoco.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <ctime>
#include <map>
#include <random>
#include <sstream>

#include "problems/errors.h"
#include "problems/inverse_map.h"

namespace softdob {
namespace {

constexpr double kParked = 100.0;             // [m] where unused mocap bodies wait
constexpr double kContactThreshold = 0.01;    // [N] a truth contact episode
constexpr double kEpisodeMergeGap = 0.3;      // [s] shorter gaps (a bounce) do not split an episode
constexpr double kApproachSpeed = 0.01;       // [m/s] the push probe's approach (0.05 mm a step)
constexpr double kProbeStiffness = 2000.0;    // [N/m] the probe controller's contact model
constexpr double kProbeTimeConstant = 0.05;   // [s] its closed-loop time constant
constexpr double kPoleStiffness = 1e5;        // [N/m] the pole's force limiter's contact model

// The generalised-force directions of chamber k at q = 0 (robot_model.h), as the bending
// moment about the local (x, y) axes per unit pressure and gain, and the axial force.
void ChamberLoad(const Model& m, int segment, int k, double* Mx, double* My, double* F) {
  const double phi = k * M_PI / 2.0;
  const double slope = m.chamber_moment_slope;
  const double d = m.segments[segment].radius;
  // tau_dx = slope / d cos(phi), tau_dy = slope / d sin(phi): (M_x, M_y) = (d tau_dy, -d tau_dx).
  *Mx = slope * std::sin(phi);
  *My = -slope * std::cos(phi);
  *F = m.segments[segment].elongation ? slope / d : 0.0;
}

std::string Num(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

std::string Vec(double x, double y, double z) { return Num(x) + " " + Num(y) + " " + Num(z); }

}  // namespace

std::string MujocoTruthOptions::Validate(int num_segments) const {
  if (links_per_segment < 2) return "links_per_segment must be >= 2";
  // MuJoCo's XML parser nests at most ~100 elements: the chain is nested bodies.
  if (links_per_segment * num_segments > 90) {
    return "at most 90 links in all (MuJoCo's XML nesting limit), got " +
           std::to_string(links_per_segment * num_segments);
  }
  for (const auto* v : {&bending_stiffness, &axial_stiffness}) {
    if (!v->empty() && static_cast<int>(v->size()) != num_segments) {
      return "per-segment stiffness: expected " + std::to_string(num_segments) + " values, got " +
             std::to_string(v->size());
    }
    for (double x : *v) {
      if (!(x > 0) || !std::isfinite(x)) return "stiffness values must be positive and finite";
    }
  }
  if (!(std::abs(stiffness_gradient) < 2.0)) return "stiffness_gradient must be in (-2, 2)";
  if (!(gain_spread >= 0 && gain_spread < 0.3)) return "gain_spread must be in [0, 0.3)";
  if (!(timestep > 0 && timestep <= 0.01)) return "timestep must be in (0, 0.01] s";
  if (!(contact_timeconst >= 2 * timestep)) return "contact_timeconst must be >= 2 timestep";
  if (!(contact_damping_ratio > 0)) return "contact_damping_ratio must be positive";
  if (!(mocap_position_noise >= 0) || !(mocap_rotation_noise >= 0)) {
    return "mocap noise must be >= 0";
  }
  return "";
}

MujocoTruthOptions ReadMujocoTruthOptions(const std::string& model_path, int num_segments) {
  MujocoTruthOptions o;
  YAML::Node root;
  try {
    root = YAML::LoadFile(model_path);
  } catch (const YAML::Exception& e) {
    throw InputError(model_path, e.mark.line + 1, "", e.what());
  }
  const YAML::Node t = root["twin"];
  if (!t) return o;
  if (!t.IsMap()) throw InputError(model_path, t.Mark().line + 1, "twin", "expected a map");
  auto get = [&](const char* key, auto* value) {
    const YAML::Node n = t[key];
    if (!n) return;
    try {
      *value = n.as<std::decay_t<decltype(*value)>>();
    } catch (const YAML::Exception&) {
      throw InputError(model_path, n.Mark().line + 1, std::string("twin.") + key,
                       "wrong type");
    }
  };
  for (const auto& kv : t) {
    static const std::vector<std::string> kKnown = {
        "links_per_segment",  "bending_stiffness",    "axial_stiffness",     "stiffness_gradient",
        "gain_spread",        "timestep",             "contact_timeconst",   "contact_damping_ratio",
        "mocap_position_noise", "mocap_rotation_noise", "seed"};
    const std::string key = kv.first.as<std::string>();
    if (std::find(kKnown.begin(), kKnown.end(), key) == kKnown.end()) {
      throw InputError(model_path, kv.first.Mark().line + 1, "twin." + key, "unknown key");
    }
  }
  get("links_per_segment", &o.links_per_segment);
  get("bending_stiffness", &o.bending_stiffness);
  get("axial_stiffness", &o.axial_stiffness);
  get("stiffness_gradient", &o.stiffness_gradient);
  get("gain_spread", &o.gain_spread);
  get("timestep", &o.timestep);
  get("contact_timeconst", &o.contact_timeconst);
  get("contact_damping_ratio", &o.contact_damping_ratio);
  get("mocap_position_noise", &o.mocap_position_noise);
  get("mocap_rotation_noise", &o.mocap_rotation_noise);
  get("seed", &o.seed);
  const std::string err = o.Validate(num_segments);
  if (!err.empty()) throw InputError(model_path, t.Mark().line + 1, "twin", err);
  return o;
}

// ---------------------------------------------------------------------------------------
// The chain's layout, shared by the MJCF writer and the simulation.

namespace {

struct LinkInfo {
  int segment = 0;   // 0-based
  int index = 0;     // joint index within the segment
  double l = 0.0;    // this segment's link length
  double l_next = 0.0;  // the next segment's link length (0 for the tip link)
  bool last_of_segment = false;
  double kx = 0, ky = 0, kz = 0;  // joint stiffness (hinge x, hinge y, slide)
  double cx = 0, cy = 0, cz = 0;  // joint damping
};

// Link stiffness scale of joint j of N with gradient g, keeping sum 1/k_j = N/k.
std::vector<double> GradientScales(int N, double g) {
  std::vector<double> w(N);
  double inv = 0.0;
  for (int j = 0; j < N; ++j) {
    w[j] = 1.0 + g * (0.5 - (j + 0.5) / N);
    inv += 1.0 / w[j];
  }
  for (double& x : w) x *= inv / N;
  return w;
}

std::vector<LinkInfo> MakeLinks(const Model& m, const MujocoTruthOptions& o) {
  const int N = o.links_per_segment;
  const std::vector<double> scale = GradientScales(N, o.stiffness_gradient);
  std::vector<LinkInfo> links;
  for (int i = 0; i < m.num_segments(); ++i) {
    const Segment& seg = m.segments[i];
    const int a = m.offset(i);
    const double L = seg.rest_length, d = seg.radius, l = L / N;
    // dx <-> hinge y, dy <-> hinge x (module comment).
    const double EI_x = o.bending_stiffness.empty() ? m.stiffness(a + 1, a + 1) * d * d * L
                                                    : o.bending_stiffness[i];
    const double EI_y = o.bending_stiffness.empty() ? m.stiffness(a, a) * d * d * L
                                                    : o.bending_stiffness[i];
    const double eta_x = m.damping(a + 1, a + 1) / m.stiffness(a + 1, a + 1);
    const double eta_y = m.damping(a, a) / m.stiffness(a, a);
    double EA = 0.0, eta_z = 0.0;
    if (seg.elongation) {
      EA = o.axial_stiffness.empty() ? m.stiffness(a + 2, a + 2) * L : o.axial_stiffness[i];
      eta_z = m.damping(a + 2, a + 2) / m.stiffness(a + 2, a + 2);
    }
    for (int j = 0; j < N; ++j) {
      LinkInfo k;
      k.segment = i;
      k.index = j;
      k.l = l;
      k.last_of_segment = (j == N - 1);
      k.l_next = (k.last_of_segment && i + 1 < m.num_segments())
                     ? m.segments[i + 1].rest_length / N : 0.0;
      k.kx = scale[j] * EI_x / l;
      k.ky = scale[j] * EI_y / l;
      k.kz = seg.elongation ? scale[j] * EA / l : 0.0;
      k.cx = eta_x * k.kx;
      k.cy = eta_y * k.ky;
      k.cz = eta_z * k.kz;
      links.push_back(k);
    }
  }
  return links;
}

std::string JointXml(const std::string& name, const char* type, const char* axis, double k,
                     double c) {
  return "<joint name=\"" + name + "\" type=\"" + type + "\" axis=\"" + axis +
         "\" stiffness=\"" + Num(k) + "\" damping=\"" + Num(c) + "\" springref=\"0\"/>";
}

std::string CylinderXml(double z0, double z1, double radius, double mass) {
  return "<geom type=\"cylinder\" fromto=\"" + Vec(0, 0, z0) + " " + Vec(0, 0, z1) +
         "\" size=\"" + Num(radius) + "\" mass=\"" + Num(mass) + "\"/>";
}

}  // namespace

std::string MakeMujocoMjcf(const Model& m, const MujocoTruthOptions& o) {
  const std::vector<LinkInfo> links = MakeLinks(m, o);
  const int N = o.links_per_segment;
  std::ostringstream x;
  x << "<mujoco model=\"" << m.name << "_mujoco_twin\">\n"
    << "  <compiler angle=\"radian\"/>\n"
    << "  <option timestep=\"" << Num(o.timestep) << "\" integrator=\"Euler\" gravity=\""
    << Vec(m.gravity.x(), m.gravity.y(), m.gravity.z()) << "\">\n"
    << "    <flag energy=\"enable\"/>\n  </option>\n"
    << "  <size nconmax=\"200\" njmax=\"800\"/>\n"
    << "  <default>\n"
    // Links: contype 1, conaffinity 0 (they touch obstacles, never each other);
    // obstacles: contype 0, conaffinity 1.
    << "    <geom contype=\"1\" conaffinity=\"0\" friction=\"0.5 0.005 0.0001\" solref=\""
    << Num(o.contact_timeconst) << " " << Num(o.contact_damping_ratio) << "\"/>\n"
    << "    <joint armature=\"0\" limited=\"false\"/>\n"
    << "  </default>\n  <worldbody>\n";
  // Segment 0's first joint sits l/2 above the base (the base half-link is rigid).
  std::string indent = "    ";
  int open = 0;
  for (size_t b = 0; b < links.size(); ++b) {
    const LinkInfo& k = links[b];
    const Segment& seg = m.segments[k.segment];
    double z_here;
    if (b == 0) {
      z_here = k.l / 2.0;
    } else {
      const LinkInfo& p = links[b - 1];
      z_here = p.last_of_segment ? p.l / 2.0 + k.l / 2.0 : p.l;
    }
    const std::string tag = std::to_string(k.segment) + "_" + std::to_string(k.index);
    x << indent << "<body name=\"b" << tag << "\" pos=\"" << Vec(0, 0, z_here) << "\">\n";
    ++open;
    indent += "  ";
    x << indent << JointXml("jx" + tag, "hinge", "1 0 0", k.kx, k.cx) << "\n";
    x << indent << JointXml("jy" + tag, "hinge", "0 1 0", k.ky, k.cy) << "\n";
    if (seg.elongation) x << indent << JointXml("jz" + tag, "slide", "0 0 1", k.kz, k.cz) << "\n";
    const double half_mass = seg.mass / (2.0 * N);
    x << indent << CylinderXml(0.0, k.l / 2.0, seg.radius, half_mass) << "\n";
    if (!k.last_of_segment) {
      x << indent << CylinderXml(k.l / 2.0, k.l, seg.radius, half_mass) << "\n";
    } else {
      x << indent << "<site name=\"e" << k.segment + 1 << "\" pos=\"" << Vec(0, 0, k.l / 2.0)
        << "\" size=\"0.002\"/>\n";
      if (k.segment + 1 < m.num_segments()) {
        const Segment& next = m.segments[k.segment + 1];
        x << indent
          << CylinderXml(k.l / 2.0, k.l / 2.0 + k.l_next / 2.0, next.radius, next.mass / (2.0 * N))
          << "\n";
      }
    }
  }
  for (; open > 0; --open) {
    indent.resize(indent.size() - 2);
    x << indent << "</body>\n";
  }
  // Obstacles on mocap bodies, parked far away until a run uses them.
  x << "    <body name=\"pusher\" mocap=\"true\" pos=\"" << Vec(kParked, 0, 0) << "\">\n"
    << "      <geom name=\"pusher\" type=\"sphere\" size=\"0.005\" contype=\"0\" conaffinity=\"1\""
    << " condim=\"1\"/>\n    </body>\n"
    << "    <body name=\"pole\" mocap=\"true\" pos=\"" << Vec(kParked, kParked, 0) << "\">\n"
    << "      <geom name=\"pole\" type=\"capsule\" fromto=\"0 0 -0.1 0 0 0.1\" size=\"0.01\""
    << " contype=\"0\" conaffinity=\"1\" friction=\"0.3 0.005 0.0001\"/>\n    </body>\n"
    << "    <body name=\"table\" mocap=\"true\" pos=\"" << Vec(-kParked, 0, 0) << "\">\n"
    << "      <geom name=\"table\" type=\"box\" size=\"" << Vec(kTableHalfSize.x(), kTableHalfSize.y(), kTableHalfSize.z()) << "\" contype=\"0\""
    << " conaffinity=\"1\"/>\n    </body>\n"
    << "  </worldbody>\n</mujoco>\n";
  return x.str();
}

// ---------------------------------------------------------------------------------------

struct MujocoTwin::Impl {
  mjModel* model = nullptr;
  std::vector<LinkInfo> links;
  std::vector<int> link_body;          // MuJoCo body id of each link
  std::map<int, int> body_link;        // body id -> link index
  std::vector<int> dof_x, dof_y, dof_z;  // per link (dof_z = -1 without elongation)
  std::vector<int> end_site;           // per segment: site e{i+1}
  int pusher_body = -1, pole_body = -1, table_body = -1;
  int pusher_geom = -1, pole_geom = -1, table_geom = -1;
  int pusher_mocap = -1, pole_mocap = -1, table_mocap = -1;
  std::vector<double> truth_gains;     // chambers: one per chamber
  // Per-dof generalised actuation for unit input a: an nv x nu map (constant: the same
  // moment on every hinge of a segment, in the hinge's own axis).
  Eigen::MatrixXd actuation;           // nv x nu

  ~Impl() {
    if (model) mj_deleteModel(model);
  }
};

namespace {

mjModel* LoadMjcf(const std::string& xml) {
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  const char* name = "twin.xml";
  CHECK_EQ(mj_makeEmptyFileVFS(vfs.get(), name, static_cast<int>(xml.size())), 0);
  const int idx = mj_findFileVFS(vfs.get(), name);
  std::memcpy(vfs->filedata[idx], xml.data(), xml.size());
  char error[1000] = "";
  mjModel* m = mj_loadXML(name, vfs.get(), error, sizeof(error));
  mj_deleteVFS(vfs.get());
  if (!m) throw InputError("", 0, "MuJoCo", std::string("the generated model was rejected: ") + error);
  return m;
}

}  // namespace

MujocoTwin::MujocoTwin(const Model& nominal, const MujocoTruthOptions& options)
    : nominal_(nominal), options_(options), impl_(std::make_unique<Impl>()) {
  const std::string err = options.Validate(nominal.num_segments());
  if (!err.empty()) throw InputError("", 0, "twin", err);
  Impl& I = *impl_;
  if (nominal.input_model == InputModel::kChambers) {
    std::mt19937_64 rng(options.seed);
    std::normal_distribution<double> normal;
    for (int c = 0; c < nominal.nu(); ++c) {
      const double g0 = nominal.chamber_gain.empty() ? 1.0 : nominal.chamber_gain[c];
      I.truth_gains.push_back(g0 * (1.0 + options.gain_spread * std::clamp(normal(rng), -3.0, 3.0)));
    }
  }
  mjcf_ = MakeMujocoMjcf(nominal, options);
  I.model = LoadMjcf(mjcf_);
  I.links = MakeLinks(nominal, options);
  const mjModel* m = I.model;
  for (size_t b = 0; b < I.links.size(); ++b) {
    const std::string tag = std::to_string(I.links[b].segment) + "_" + std::to_string(I.links[b].index);
    const int body = mj_name2id(m, mjOBJ_BODY, ("b" + tag).c_str());
    CHECK_GE(body, 0);
    I.link_body.push_back(body);
    I.body_link[body] = static_cast<int>(b);
    auto dof = [&](const std::string& j) {
      const int id = mj_name2id(m, mjOBJ_JOINT, j.c_str());
      return id < 0 ? -1 : m->jnt_dofadr[id];
    };
    I.dof_x.push_back(dof("jx" + tag));
    I.dof_y.push_back(dof("jy" + tag));
    I.dof_z.push_back(dof("jz" + tag));
  }
  for (int i = 0; i < nominal.num_segments(); ++i) {
    I.end_site.push_back(mj_name2id(m, mjOBJ_SITE, ("e" + std::to_string(i + 1)).c_str()));
    CHECK_GE(I.end_site.back(), 0);
  }
  I.pusher_body = mj_name2id(m, mjOBJ_BODY, "pusher");
  I.pole_body = mj_name2id(m, mjOBJ_BODY, "pole");
  I.table_body = mj_name2id(m, mjOBJ_BODY, "table");
  I.pusher_geom = mj_name2id(m, mjOBJ_GEOM, "pusher");
  I.pole_geom = mj_name2id(m, mjOBJ_GEOM, "pole");
  I.table_geom = mj_name2id(m, mjOBJ_GEOM, "table");
  I.pusher_mocap = m->body_mocapid[I.pusher_body];
  I.pole_mocap = m->body_mocapid[I.pole_body];
  I.table_mocap = m->body_mocapid[I.table_body];
  // Actuation map (module comment): per unit input, the moment on every hinge of its
  // segment and the force on every slide.
  I.actuation = Eigen::MatrixXd::Zero(m->nv, nominal.nu());
  const int per = nominal.inputs_per_segment();
  for (size_t b = 0; b < I.links.size(); ++b) {
    const int i = I.links[b].segment;
    for (int k = 0; k < per; ++k) {
      const int col = i * per + k;
      double Mx = 0, My = 0, F = 0;
      if (nominal.input_model == InputModel::kChambers) {
        ChamberLoad(nominal, i, k, &Mx, &My, &F);
        Mx *= I.truth_gains[col];
        My *= I.truth_gains[col];
        F *= I.truth_gains[col];
      } else {
        (k == 0 ? Mx : My) = 1.0;  // paired torques (u_x, u_y) about the local axes
      }
      I.actuation(I.dof_x[b], col) = Mx;
      I.actuation(I.dof_y[b], col) = My;
      if (I.dof_z[b] >= 0) I.actuation(I.dof_z[b], col) = F;
    }
  }
}

MujocoTwin::~MujocoTwin() = default;

int MujocoTwin::num_links() const { return static_cast<int>(impl_->links.size()); }
int MujocoTwin::nv() const { return impl_->model->nv; }

// ---------------------------------------------------------------------------------------
// Simulation.

namespace {

using RowMat3 = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;

struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using DataPtr = std::unique_ptr<mjData, DataDeleter>;

// Where body point (segment, s) lies on the chain: a link and the offset along its z axis.
struct ChainPoint {
  int link = 0;
  double z = 0.0;
};

ChainPoint LocatePoint(const std::vector<LinkInfo>& links, int N, int segment, double s) {
  const double l = links[segment * N].l;
  const double a = s * N * l;  // arc length from the segment's base
  if (a >= l / 2.0 || segment == 0) {
    const int j = std::clamp(static_cast<int>(std::floor(a / l - 0.5)), 0, N - 1);
    return {segment * N + j, a - (j + 0.5) * l};
  }
  // The first half-link of a segment is rigid with the previous segment's last link.
  const int prev = segment * N - 1;
  return {prev, links[prev].l / 2.0 + a};
}

// The inverse: a world point on link b to (segment 1-based, s).
void PointToSegment(const std::vector<LinkInfo>& links, int N, int b, double z, int* segment,
                    double* s) {
  const LinkInfo& k = links[b];
  double a;
  int seg = k.segment;
  if (k.last_of_segment && z > k.l / 2.0 && k.l_next > 0) {
    ++seg;
    a = z - k.l / 2.0;
    *s = std::clamp(a / (N * k.l_next), 0.0, 1.0);
  } else {
    a = (k.index + 0.5) * k.l + z;
    *s = std::clamp(a / (N * k.l), 0.0, 1.0);
  }
  *segment = seg + 1;
}

Eigen::Vector3d BodyPos(const mjData* d, int body) {
  return Eigen::Map<const Eigen::Vector3d>(d->xpos + 3 * body);
}
RowMat3 BodyRot(const mjData* d, int body) { return Eigen::Map<const RowMat3>(d->xmat + 9 * body); }

void SetMocap(mjData* d, int mocap, const Eigen::Vector3d& p,
              const Eigen::Quaterniond& R = Eigen::Quaterniond::Identity()) {
  for (int i = 0; i < 3; ++i) d->mocap_pos[3 * mocap + i] = p[i];
  d->mocap_quat[4 * mocap + 0] = R.w();
  d->mocap_quat[4 * mocap + 1] = R.x();
  d->mocap_quat[4 * mocap + 2] = R.y();
  d->mocap_quat[4 * mocap + 3] = R.z();
}

// Trapezoid profile in [0, 1]: 0 before t0, up over `ramp`, 1, down to 0 at t1.
double Trapezoid(double t, double t0, double t1, double ramp) {
  if (t <= t0 || t >= t1) return 0.0;
  if (ramp <= 0) return 1.0;
  return std::clamp(std::min(t - t0, t1 - t) / ramp, 0.0, 1.0);
}

// CPU time of the calling thread [s]: the real-time factor is per CPU second, so that a
// shared machine's other work does not change it (wall time is reported beside it).
double ThreadCpuSeconds() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

enum Source { kPusher = 0, kPole = 1, kTable = 2, kNumSources = 3 };

// The contact loads on the arm at the current state, per obstacle.
struct ContactLoads {
  Eigen::Vector3d force[kNumSources];
  Eigen::Vector3d point[kNumSources];   // force-weighted contact point
  int link[kNumSources];                // link of the largest contact
  double largest[kNumSources];
  double pusher_normal = 0.0;           // |normal force| of the probe [N]
};

ContactLoads CalcContactLoads(const mjModel* m, const mjData* d, const MujocoTwin::Impl& I) {
  ContactLoads L;
  double weight[kNumSources] = {0, 0, 0};
  for (int s = 0; s < kNumSources; ++s) {
    L.force[s].setZero();
    L.point[s].setZero();
    L.link[s] = -1;
    L.largest[s] = 0.0;
  }
  for (int c = 0; c < d->ncon; ++c) {
    const mjContact& con = d->contact[c];
    int src = -1, arm_geom = -1;
    double sign = 1.0;  // mj_contactForce: the force on geom2, normal from geom1 to geom2
    for (int side = 0; side < 2; ++side) {
      const int g = side == 0 ? con.geom1 : con.geom2;
      const int other = side == 0 ? con.geom2 : con.geom1;
      const int s = g == I.pusher_geom ? kPusher : g == I.pole_geom ? kPole
                  : g == I.table_geom  ? kTable : -1;
      if (s >= 0) {
        src = s;
        arm_geom = other;
        sign = side == 0 ? 1.0 : -1.0;
      }
    }
    if (src < 0) continue;
    const auto it = I.body_link.find(m->geom_bodyid[arm_geom]);
    if (it == I.body_link.end()) continue;
    mjtNum f6[6];
    mj_contactForce(m, d, c, f6);
    const Eigen::Map<const RowMat3> frame(con.frame);
    const Eigen::Vector3d f = sign * (frame.transpose() * Eigen::Vector3d(f6[0], f6[1], f6[2]));
    const Eigen::Vector3d p(con.pos[0], con.pos[1], con.pos[2]);
    L.force[src] += f;
    L.point[src] += f.norm() * p;
    weight[src] += f.norm();
    if (f.norm() > L.largest[src]) {
      L.largest[src] = f.norm();
      L.link[src] = it->second;
    }
    if (src == kPusher) L.pusher_normal += std::abs(f6[0]);
  }
  for (int s = 0; s < kNumSources; ++s) {
    if (weight[s] > 0) L.point[s] /= weight[s];
  }
  return L;
}

// The force-controlled push probe (PointPush).
class PushProbe {
 public:
  PushProbe(const MujocoTwin::Impl& I, int N) : I_(I), N_(N) {}

  void Step(const std::vector<PointPush>& pushes, double t, double h, double measured,
            mjData* d) {
    int active = -1;
    for (size_t k = 0; k < pushes.size(); ++k) {
      if (t >= pushes[k].t_start && t < pushes[k].t_end) active = static_cast<int>(k);
    }
    if (active != current_) Begin(pushes, active, d);
    if (active < 0) return;
    const PointPush& p = pushes[active];
    const double target = p.force * Trapezoid(t, p.t_start, p.t_end, p.ramp);
    if (measured <= 1e-9) {
      // Not touching: approach (or, when the target is 0, stay back).
      delta_ += (target > 0 ? 1.0 : -1.0) * kApproachSpeed * h;
    } else {
      // Integral force control: delta' = (F* - F) / (k_c tau_c) with a nominal contact
      // stiffness (MuJoCo's contacts at these settings: ~3e3 N/m, measured) and a 50 ms
      // closed-loop time constant.
      delta_ += h * (target - measured) / (kProbeStiffness * kProbeTimeConstant);
    }
    // MuJoCo's soft contact at this timestep indents by millimetres (a soft skin); the
    // probe may go as deep as the link's radius.
    delta_ = std::clamp(delta_, -0.005, radius_);
    // The push direction made normal to the backbone where it is now: a soft arm turns by
    // up to a radian under a push, and a probe held along its first normal would cut into
    // the link by (r + r_p)(1 - cos) whatever the indentation (a 0.2 N push went to 11 N).
    const Eigen::Vector3d tz = BodyRot(d, I_.link_body[cp_.link]).col(2);
    const Eigen::Vector3d n = direction_ - direction_.dot(tz) * tz;
    if (n.norm() > 1e-6) n_ = n.normalized();
    const Eigen::Vector3d pt = PointNow(d);
    SetMocap(d, I_.pusher_mocap, pt - n_ * (radius_ + p.radius - delta_));
  }

 private:
  Eigen::Vector3d PointNow(const mjData* d) const {
    const int body = I_.link_body[cp_.link];
    return BodyPos(d, body) + BodyRot(d, body).col(2) * cp_.z;
  }

  void Begin(const std::vector<PointPush>& pushes, int active, mjData* d) {
    current_ = active;
    if (active < 0) {
      SetMocap(d, I_.pusher_mocap, Eigen::Vector3d(kParked, 0, 0));
      return;
    }
    const PointPush& p = pushes[active];
    cp_ = LocatePoint(I_.links, N_, p.segment, p.s);
    radius_ = I_.model->geom_size[3 * FirstGeom(cp_.link)];
    // The push direction, made normal to the backbone at the point.
    const Eigen::Vector3d tz = BodyRot(d, I_.link_body[cp_.link]).col(2);
    direction_ = p.direction.normalized();
    n_ = direction_ - direction_.dot(tz) * tz;
    CHECK_GT(n_.norm(), 1e-6) << "push direction along the backbone";
    n_.normalize();
    delta_ = -0.001;  // 1 mm off the surface
  }

  int FirstGeom(int link) const { return I_.model->body_geomadr[I_.link_body[link]]; }

  const MujocoTwin::Impl& I_;
  int N_;
  int current_ = -1;
  ChainPoint cp_;
  Eigen::Vector3d direction_ = Eigen::Vector3d::UnitX();  // the push's, unit
  Eigen::Vector3d n_ = Eigen::Vector3d::UnitX();           // its part normal to the backbone
  double delta_ = 0.0, radius_ = 0.0;
};

Eigen::Quaterniond ZTo(const Eigen::Vector3d& axis) {
  return Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), axis.normalized());
}

// The pole follows its scripted path, but stops advancing while its contact force exceeds
// force_cap (a hand-held or compliantly mounted pole): it then holds until it retracts.
class PoleDriver {
 public:
  explicit PoleDriver(const MujocoTwin::Impl& I) : I_(I) {}
  void Step(const std::vector<PoleMove>& moves, double t, double h, double force, mjData* d) {
    for (size_t k = 0; k < moves.size(); ++k) {
      const PoleMove& p = moves[k];
      if (t < p.t_start || t >= p.t_end) continue;
      if (static_cast<int>(k) != current_) {
        current_ = static_cast<int>(k);
        x_ = 0.0;
        touched_ = false;
      }
      const double target = Trapezoid(t, p.t_start, p.t_end, p.approach);
      const double rate = 1.0 / std::max(p.approach, h);
      // Advance toward the profile at most at its own rate, and in contact at most as an
      // integral force controller toward force_cap allows (a stiff contact model, 1e5 N/m,
      // so the loop stays stable where the arm is stiffest, near its base); retract freely.
      // Once it has touched, it stays force-limited for this move: a light arm bounces off
      // a rigid pole, and advancing at full rate between bounces would hammer it.
      touched_ = touched_ || force > 0.0;
      double step = rate * h;
      if (touched_) {
        step = std::min(step, h * (p.force_cap - force) /
                                  (kPoleStiffness * kProbeTimeConstant * std::max(p.travel, 1e-6)));
      }
      x_ = std::min(target, x_ + step);
      SetMocap(d, I_.pole_mocap, p.p_start + p.travel * x_ * p.direction.normalized(), ZTo(p.axis));
      return;
    }
    current_ = -1;
    SetMocap(d, I_.pole_mocap, Eigen::Vector3d(kParked, kParked, 0));
  }

 private:
  const MujocoTwin::Impl& I_;
  int current_ = -1;
  double x_ = 0.0;
  bool touched_ = false;
};

// Rotation by a rotation vector (AngleAxis of its norm).
Eigen::Matrix3d Exp(const Eigen::Vector3d& w) {
  const double a = w.norm();
  if (a < 1e-15) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(a, w / a).toRotationMatrix();
}

// Motion capture of one sample: the segment-end frames, noisy and exact, mapped to q.
struct MocapSample {
  Eigen::VectorXd q, q_clean;
  Eigen::VectorXd frames;  // 7 n: x, y, z, qx, qy, qz, qw per end
};

MocapSample CaptureFrames(const Model& nominal, const MujocoTwin::Impl& I,
                          const MujocoTruthOptions& o, const mjData* d, std::mt19937_64* rng) {
  std::normal_distribution<double> normal;
  const int n = nominal.num_segments();
  std::vector<Eigen::Matrix3d> R(n + 1, Eigen::Matrix3d::Identity()), Rn = R;
  std::vector<Eigen::Vector3d> p(n + 1, Eigen::Vector3d::Zero()), pn = p;
  MocapSample out;
  out.frames.resize(7 * n);
  for (int i = 0; i < n; ++i) {
    const int site = I.end_site[i];
    R[i + 1] = Eigen::Map<const RowMat3>(d->site_xmat + 9 * site);
    p[i + 1] = Eigen::Map<const Eigen::Vector3d>(d->site_xpos + 3 * site);
    Eigen::Vector3d dp, dw;
    for (int a = 0; a < 3; ++a) dp[a] = o.mocap_position_noise * normal(*rng);
    for (int a = 0; a < 3; ++a) dw[a] = o.mocap_rotation_noise * normal(*rng);
    pn[i + 1] = p[i + 1] + dp;
    Rn[i + 1] = R[i + 1] * Exp(dw);
    const Eigen::Quaterniond qn(Rn[i + 1]);
    out.frames.segment<7>(7 * i) << pn[i + 1], qn.x(), qn.y(), qn.z(), qn.w();
  }
  out.q = InvertFrames(nominal, Rn, pn);
  out.q_clean = InvertFrames(nominal, R, p, nullptr, /*refine=*/false);
  return out;
}

// Maximal runs of samples above the threshold, gaps under kEpisodeMergeGap merged.
std::vector<std::pair<int, int>> Episodes(const Eigen::VectorXd& t, const std::vector<double>& f) {
  std::vector<std::pair<int, int>> runs;
  for (int k = 0; k < static_cast<int>(f.size()); ++k) {
    if (f[k] <= kContactThreshold) continue;
    if (!runs.empty() && t[k] - t[runs.back().second] <= kEpisodeMergeGap) {
      runs.back().second = k;
    } else {
      runs.push_back({k, k});
    }
  }
  return runs;
}

// Per-sample, per-source truth recorded during a run.
struct SourceTrace {
  std::vector<double> norm;
  std::vector<Eigen::Vector3d> force;
  std::vector<int> segment;
  std::vector<double> s;
};

std::vector<MujocoContact> ExtractContacts(const MujocoRun& run, const Eigen::VectorXd& t,
                                           const SourceTrace (&trace)[kNumSources]) {
  static const char* kKinds[kNumSources] = {"push", "pole", "table"};
  std::vector<MujocoContact> contacts;
  for (int src = 0; src < kNumSources; ++src) {
    for (const auto& [a, b] : Episodes(t, trace[src].norm)) {
      MujocoContact c;
      c.kind = kKinds[src];
      c.t_on = t[a];
      c.t_off = t[b];
      // The mean force over the middle half of the episode, and the body point of its
      // largest sample (gap samples of a bounce have no contact point; the largest, above
      // the threshold, always has one).
      const int q0 = a + (b - a) / 4, q1 = std::max(q0, b - (b - a) / 4);
      for (int k = q0; k <= q1; ++k) c.force += trace[src].force[k];
      c.force /= (q1 - q0 + 1);
      int largest = a;
      for (int k = a; k <= b; ++k) {
        if (trace[src].norm[k] > trace[src].norm[largest]) largest = k;
      }
      c.segment = trace[src].segment[largest];
      c.s = trace[src].s[largest];
      const int mid = (a + b) / 2;
      const double tm = t[mid];
      if (src == kPusher) {
        for (size_t k = 0; k < run.pushes.size(); ++k) {
          if (tm >= run.pushes[k].t_start && tm < run.pushes[k].t_end) c.source = static_cast<int>(k);
        }
      } else if (src == kPole) {
        for (size_t k = 0; k < run.poles.size(); ++k) {
          if (tm >= run.poles[k].t_start && tm < run.poles[k].t_end) c.source = static_cast<int>(k);
        }
      }
      contacts.push_back(c);
    }
  }
  std::sort(contacts.begin(), contacts.end(),
            [](const MujocoContact& x, const MujocoContact& y) { return x.t_on < y.t_on; });
  return contacts;
}

// Records sample k at time tk: motion capture, inputs, and the truth per obstacle.
void RecordSample(const Model& nominal, const MujocoTwin::Impl& I, const MujocoTruthOptions& o,
                  const MujocoRun& run, int k, double tk, const mjData* d, std::mt19937_64* rng,
                  MujocoLog* log, SourceTrace (&trace)[kNumSources]) {
  const ContactLoads L = CalcContactLoads(I.model, d, I);
  const MocapSample mc = CaptureFrames(nominal, I, o, d, rng);
  log->t[k] = tk;
  log->q.row(k) = mc.q.transpose();
  log->q_clean.row(k) = mc.q_clean.transpose();
  log->u.row(k) = run.inputs(tk).transpose();
  log->frames.row(k) = mc.frames.transpose();
  Eigen::Vector3d f_total = Eigen::Vector3d::Zero(), p_w = Eigen::Vector3d::Zero();
  double w = 0.0;
  for (int src = 0; src < kNumSources; ++src) {
    f_total += L.force[src];
    p_w += L.force[src].norm() * L.point[src];
    w += L.force[src].norm();
    int seg = 0;
    double s = 0.0;
    if (L.link[src] >= 0) {
      const int body = I.link_body[L.link[src]];
      const double z = (L.point[src] - BodyPos(d, body)).dot(BodyRot(d, body).col(2));
      PointToSegment(I.links, o.links_per_segment, L.link[src], z, &seg, &s);
    }
    trace[src].norm.push_back(L.force[src].norm());
    trace[src].force.push_back(L.force[src]);
    trace[src].segment.push_back(seg);
    trace[src].s.push_back(s);
  }
  log->f_ext.row(k) = f_total.transpose();
  log->p_ext.row(k) = (w > 0 ? Eigen::Vector3d(p_w / w) : Eigen::Vector3d::Zero()).transpose();
}

void CheckRun(const MujocoRun& run, const MujocoTruthOptions& o, int nu) {
  CHECK(run.inputs) << run.name << ": no input signal";
  CHECK_EQ(run.inputs(0.0).size(), nu) << run.name << ": input size";
  const double ratio = run.sample_period / o.timestep;
  CHECK_LT(std::abs(ratio - std::round(ratio)), 1e-6)
      << run.name << ": the sample period must be a multiple of the timestep";
  CHECK_LE(run.boxes.size(), 1u) << run.name << ": at most one box";
  for (size_t k = 1; k < run.pushes.size(); ++k) {
    CHECK_GE(run.pushes[k].t_start, run.pushes[k - 1].t_end) << run.name << ": pushes overlap";
  }
}

}  // namespace

MujocoLog MujocoTwin::Simulate(const MujocoRun& run) const {
  const Impl& I = *impl_;
  const mjModel* m = I.model;
  const int nq = nominal_.nq(), nu = nominal_.nu(), n = nominal_.num_segments();
  const int N = options_.links_per_segment;
  CheckRun(run, options_, nu);
  const auto wall0 = std::chrono::steady_clock::now();
  const double cpu0 = ThreadCpuSeconds();
  DataPtr data(mj_makeData(m));
  mjData* d = data.get();

  const double h = options_.timestep;
  const int substeps = static_cast<int>(std::lround(run.sample_period / h));
  const int samples = static_cast<int>(std::floor(run.duration / run.sample_period + 1e-9)) + 1;
  MujocoLog log;
  log.t.resize(samples);
  log.q.resize(samples, nq);
  log.q_clean.resize(samples, nq);
  log.u.resize(samples, nu);
  log.f_ext.resize(samples, 3);
  log.p_ext.resize(samples, 3);
  log.frames.resize(samples, 7 * n);
  SourceTrace trace[kNumSources];
  std::mt19937_64 rng(run.mocap_seed);
  PushProbe probe(I, N);
  PoleDriver pole(I);
  Eigen::VectorXd u(nu);
  double E0 = 0.0, W_in = 0.0, W_diss = 0.0, worst = 0.0, scale = 0.0;
  mj_forward(m, d);
  for (int k = 0; k < samples; ++k) {
    const double tk = k * run.sample_period;
    RecordSample(nominal_, I, options_, run, k, tk, d, &rng, &log, trace);
    if (k == 0) E0 = d->energy[0] + d->energy[1];
    if (k + 1 == samples) break;
    // Integrate to t_{k+1}: inputs, the probe and the pole updated at every step.
    for (int j = 0; j < substeps; ++j) {
      const double t = tk + j * h;
      u = run.inputs(t);
      Eigen::Map<Eigen::VectorXd>(d->qfrc_applied, m->nv) = I.actuation * u;
      const ContactLoads now = CalcContactLoads(m, d, I);
      probe.Step(run.pushes, t, h, now.pusher_normal, d);
      pole.Step(run.poles, t, h, now.force[kPole].norm(), d);
      if (!run.boxes.empty()) {
        const BoxObstacle& box = run.boxes[0];
        if (t >= box.t_appear) {
          SetMocap(d, I.table_mocap, box.center, Eigen::Quaterniond(box.R));
        }
      }
      const Eigen::Map<const Eigen::VectorXd> v0(d->qvel, m->nv);
      const Eigen::VectorXd v_before = v0;
      mj_step(m, d);
      if (!std::isfinite(d->qpos[0]) || d->warning[mjWARN_BADQACC].number > 0) {
        log.ok = false;
        log.error = run.name + ": MuJoCo diverged at t = " + std::to_string(t) + " s";
        return log;
      }
      const Eigen::Map<const Eigen::VectorXd> v1(d->qvel, m->nv);
      const Eigen::VectorXd v_mid = 0.5 * (v_before + v1);
      const Eigen::Map<const Eigen::VectorXd> fa(d->qfrc_applied, m->nv);
      const Eigen::Map<const Eigen::VectorXd> damp(m->dof_damping, m->nv);
      W_in += h * fa.dot(v_mid);
      W_diss += h * (damp.array() * v1.array().square()).sum();
      const double dE = d->energy[0] + d->energy[1] - E0;
      scale = std::max(scale, std::abs(dE) + W_diss + std::abs(W_in));
      worst = std::max(worst, std::abs(dE - W_in + W_diss));
    }
  }
  log.contacts = ExtractContacts(run, log.t, trace);
  log.energy_error = scale > 0 ? worst / scale : 0.0;
  log.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  log.cpu_seconds = ThreadCpuSeconds() - cpu0;
  log.realtime_factor = log.cpu_seconds > 0 ? run.duration / log.cpu_seconds : 0.0;
  return log;
}

namespace {

// The chain after `settle` s at constant inputs u, no contact (positions computed).
DataPtr Settle(const MujocoTwin::Impl& I, const Eigen::VectorXd& u, double settle, double h) {
  const mjModel* m = I.model;
  DataPtr data(mj_makeData(m));
  mjData* d = data.get();
  const Eigen::VectorXd tau = I.actuation * u;
  const int steps = static_cast<int>(std::ceil(settle / h));
  for (int j = 0; j < steps; ++j) {
    Eigen::Map<Eigen::VectorXd>(d->qfrc_applied, m->nv) = tau;
    mj_step(m, d);
  }
  mj_forward(m, d);
  return data;
}

}  // namespace

MujocoTwin::Rest MujocoTwin::SettleAt(const Eigen::VectorXd& u, double settle) const {
  const Impl& I = *impl_;
  const DataPtr data = Settle(I, u, settle, options_.timestep);
  const mjData* d = data.get();
  Rest rest;
  const int n = nominal_.num_segments();
  std::vector<Eigen::Matrix3d> R(n + 1, Eigen::Matrix3d::Identity());
  rest.frame_origins.assign(n + 1, Eigen::Vector3d::Zero());
  for (int i = 0; i < n; ++i) {
    R[i + 1] = Eigen::Map<const RowMat3>(d->site_xmat + 9 * I.end_site[i]);
    rest.frame_origins[i + 1] = Eigen::Map<const Eigen::Vector3d>(d->site_xpos + 3 * I.end_site[i]);
  }
  rest.frame_rotations = R;
  rest.q = InvertFrames(nominal_, R, rest.frame_origins);
  rest.qpos = Eigen::Map<const Eigen::VectorXd>(d->qpos, I.model->nq);
  return rest;
}

void MujocoTwin::BodyPointAtRest(const Rest& rest, int segment, double s, Eigen::Vector3d* p,
                                 Eigen::Vector3d* tangent) const {
  const Impl& I = *impl_;
  const mjModel* m = I.model;
  CHECK_EQ(rest.qpos.size(), m->nq) << "rest: not from SettleAt of this twin";
  DataPtr data(mj_makeData(m));
  mjData* d = data.get();
  Eigen::Map<Eigen::VectorXd>(d->qpos, m->nq) = rest.qpos;
  mj_kinematics(m, d);
  const ChainPoint cp = LocatePoint(I.links, options_.links_per_segment, segment, s);
  const int body = I.link_body[cp.link];
  *tangent = BodyRot(d, body).col(2);
  *p = BodyPos(d, body) + *tangent * cp.z;
}

// ---------------------------------------------------------------------------------------
// CSV layouts.

std::vector<std::string> MujocoLogColumns(const Model& nominal) {
  std::vector<std::string> c = {"t"};
  for (int a = 0; a < nominal.nq(); ++a) c.push_back("q" + std::to_string(a));
  for (int a = 0; a < nominal.nu(); ++a) c.push_back("u" + std::to_string(a));
  for (const char* p : {"f_ext", "p_ext"}) {
    for (int a = 0; a < 3; ++a) c.push_back(p + std::to_string(a));
  }
  for (int a = 0; a < nominal.nq(); ++a) c.push_back("q_clean" + std::to_string(a));
  return c;
}

Eigen::MatrixXd MujocoLogTable(const MujocoLog& log) {
  const Eigen::Index rows = log.t.size();
  Eigen::MatrixXd T(rows, 1 + 2 * log.q.cols() + log.u.cols() + 6);
  T << log.t, log.q, log.u, log.f_ext, log.p_ext, log.q_clean;
  return T;
}

std::vector<std::string> MujocoFrameColumns(int num_segments) {
  std::vector<std::string> c = {"t"};
  for (int k = 1; k <= num_segments; ++k) {
    for (const char* f : {"x", "y", "z", "qx", "qy", "qz", "qw"}) {
      c.push_back("e" + std::to_string(k) + "_" + f);
    }
  }
  return c;
}

Eigen::MatrixXd MujocoFrameTable(const MujocoLog& log) {
  Eigen::MatrixXd T(log.t.size(), 1 + log.frames.cols());
  T << log.t, log.frames;
  return T;
}

std::vector<std::string> MujocoContactColumns() {
  return {"contact", "kind", "t_on", "t_off", "segment", "s", "f0", "f1", "f2"};
}

Eigen::MatrixXd MujocoContactTable(const std::vector<MujocoContact>& contacts) {
  Eigen::MatrixXd T(contacts.size(), 9);
  for (size_t i = 0; i < contacts.size(); ++i) {
    const MujocoContact& c = contacts[i];
    const double kind = c.kind == "push" ? 0 : c.kind == "pole" ? 1 : 2;
    T.row(i) << double(i + 1), kind, c.t_on, c.t_off, double(c.segment), c.s, c.force.x(),
        c.force.y(), c.force.z();
  }
  return T;
}

}  // namespace softdob
