#include "solver/free_flight.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "common/errors.hpp"
#include "common/text.hpp"

namespace upanel::solver {

namespace {

flight::DegreesOfFreedom dof_of(const FreeFlightSpec& f) {
  flight::DegreesOfFreedom d;
  d.translation = f.translation;
  d.rotation = f.rotation;
  return d;
}

}  // namespace

FrameState FreeFlight::frame_of(const Body& b, const flight::RigidBodyState& s) {
  FrameState f;
  f.pose.rotation = s.attitude.toRotationMatrix();
  const Eigen::Vector3d arm = f.pose.rotation * b.cg;  // origin to CG, world
  f.pose.translation = s.position - arm;
  f.angular_velocity = f.pose.rotation * s.rates;
  f.velocity = s.velocity - f.angular_velocity.cross(arm);
  return f;
}

flight::RigidBodyState flight_state(const snapshot::FlightRow& row) {
  flight::RigidBodyState s;
  s.position = row.position;
  s.velocity = row.velocity;
  s.attitude = Eigen::Quaterniond(row.attitude(0), row.attitude(1), row.attitude(2), row.attitude(3));
  s.rates = row.rates;
  return s;
}

FreeFlight::FreeFlight(const std::vector<BodySpec>& bodies, double dt, const Eigen::Vector3d& freestream)
    : dt_(dt), freestream_(freestream) {
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    const BodySpec& spec = bodies[i];
    if (!spec.free.enabled) continue;
    const FreeFlightSpec& f = spec.free;
    Body b{
        static_cast<int>(i),
        spec.name,
        flight::RigidBody(flight::MassProperties{f.mass, f.inertia}, dof_of(f), Eigen::Vector3d(0.0, 0.0, -f.gravity)),
        f.cg,
        f.thrust_force,
        f.thrust_moment,
        {},
        {},
        {},
        false,
        false,
        std::nullopt,
        0.5 * std::max(spec.reference.chord, spec.reference.span),
        spec.reference.velocity,
        {},
        0.0,
        false,
        {},
        0.0};
    const Pose pose = pose_from_placement(spec.placement);
    b.state.attitude = Eigen::Quaterniond(pose.rotation).normalized();
    const Eigen::Vector3d arm = pose.rotation * f.cg;
    b.state.position = pose.translation + arm;
    b.state.rates = f.rates;
    b.state.velocity = spec.motion.velocity + (pose.rotation * f.rates).cross(arm);
    free_.push_back(std::move(b));
  }
}

std::vector<int> FreeFlight::bodies() const {
  std::vector<int> out;
  for (const Body& b : free_) out.push_back(b.index);
  return out;
}

void FreeFlight::set_apparent_mass(int index, const flight::ApparentMass& apparent) {
  for (Body& b : free_)
    if (b.index == index)
      b.dynamics = flight::RigidBody(b.dynamics.mass_properties(), b.dynamics.degrees_of_freedom(),
                                     b.dynamics.gravity(), apparent);
}

flight::ApparentMass FreeFlight::apparent_mass(int index) const {
  for (const Body& b : free_)
    if (b.index == index) return b.dynamics.apparent_mass();
  return {};
}

flight::Loads FreeFlight::corrected(const Body& b, const flight::Loads& raw, const flight::RigidBodyState& now,
                                    const std::optional<flight::RigidBodyState>& before) const {
  if (!before || !(dt_ > 0.0)) return raw;
  const flight::ApparentMass& a = b.dynamics.apparent_mass();
  const Eigen::Matrix3d r = now.attitude.toRotationMatrix();
  flight::Loads out = raw;
  out.force += r * (a.translation * (r.transpose() * (now.velocity - before->velocity) / dt_));
  out.moment += a.rotation * ((now.rates - before->rates) / dt_);
  return out;
}

void FreeFlight::place(KinematicTree& tree) const {
  for (const Body& b : free_) tree.set_free_state(b.index, frame_of(b, b.state));
}

void FreeFlight::coast(double t) {
  if (t <= 0.0) return;
  for (Body& b : free_) {
    const flight::RigidBody held(b.dynamics.mass_properties(), flight::DegreesOfFreedom::none());
    b.state = held.step(0.0, t, b.state, {});
  }
}

flight::Loads FreeFlight::raw_loads(const Body& b, const std::vector<Resultant>& resultants,
                                    const std::vector<FrameState>& states, const std::vector<int>& parents) const {
  // The loads on the free body and on every body whose chain of parents reaches it, carried
  // to its CG: M_cg = M_o + (x_o - x_cg) x F.
  Eigen::Vector3d force = Eigen::Vector3d::Zero(), moment = Eigen::Vector3d::Zero();
  for (std::size_t j = 0; j < resultants.size(); ++j) {
    if (static_cast<int>(j) != b.index && !is_ancestor(parents, b.index, static_cast<int>(j))) continue;
    force += resultants[j].force;
    moment += resultants[j].moment + (states[j].pose.translation - b.state.position).cross(resultants[j].force);
  }
  return flight::Loads{force, b.state.attitude.toRotationMatrix().transpose() * moment};
}

std::vector<snapshot::FlightRow> FreeFlight::record(int k, double t, const std::vector<Resultant>& resultants,
                                                    const std::vector<FrameState>& states,
                                                    const std::vector<int>& parents, bool coupled, int solves) {
  std::vector<snapshot::FlightRow> rows;
  for (Body& b : free_) {
    const flight::Loads raw = raw_loads(b, resultants, states, parents);
    const Eigen::Matrix3d r = b.state.attitude.toRotationMatrix();
    b.aero_prev = b.aero;
    b.have_prev = b.have_aero && coupled;
    b.aero = corrected(b, raw, b.state, b.last);
    b.have_aero = coupled;
    b.last = b.state;

    snapshot::FlightRow row;
    row.step = k;
    row.time = t;
    row.body = b.name;
    row.position = b.state.position;
    row.velocity = b.state.velocity;
    row.attitude =
        Eigen::Vector4d(b.state.attitude.w(), b.state.attitude.x(), b.state.attitude.y(), b.state.attitude.z());
    row.rates = b.state.rates;
    row.euler_deg = flight::euler_angles_rad(b.state.attitude) * (180.0 / M_PI);
    row.load_factor = flight::load_factor(b.dynamics.mass_properties(), b.state, raw.force + r * b.thrust_force);
    row.force = raw.force;
    row.moment = raw.moment;
    row.coupled = coupled;
    row.solves = solves;
    row.change = b.change;
    b.change = 0.0;
    rows.push_back(std::move(row));
  }
  return rows;
}

flight::RigidBodyState FreeFlight::moved(const Body& b, const flight::RigidBodyState& from, double t, double dt,
                                         const flight::Loads& base, const flight::Loads& slope) const {
  const flight::LoadsFunction loads = [&](double ts, const flight::RigidBodyState& s) {
    const double x = (ts - t) / dt;
    flight::Loads l;
    l.force = base.force + x * slope.force + s.attitude.toRotationMatrix() * b.thrust_force;
    l.moment = base.moment + x * slope.moment + b.thrust_moment;
    return l;
  };
  return b.dynamics.step(t, dt, from, loads);
}

void FreeFlight::advance(double t, double dt) {
  for (Body& b : free_) {
    const flight::Loads a = b.have_aero ? b.aero : flight::Loads{};
    const flight::Loads a0 = b.have_prev ? b.aero_prev : a;
    b.start = b.state;
    b.start_time = t;
    b.advanced_coupled = b.have_aero;
    b.state = moved(b, b.state, t, dt, a, flight::Loads{a.force - a0.force, a.moment - a0.moment});
  }
}

bool FreeFlight::can_correct() const {
  if (free_.empty() || !(dt_ > 0.0)) return false;
  for (const Body& b : free_)
    if (!b.advanced_coupled) return false;
  return true;
}

double FreeFlight::correct(const std::vector<Resultant>& resultants, const std::vector<FrameState>& states,
                           const std::vector<int>& parents) {
  double worst = 0.0;
  for (Body& b : free_) {
    const flight::Loads end = corrected(b, raw_loads(b, resultants, states, parents), b.state, b.last);
    b.candidate = moved(b, b.start, b.start_time, dt_, b.aero,
                        flight::Loads{end.force - b.aero.force, end.moment - b.aero.moment});
    const double airspeed = std::max((b.state.velocity - freestream_).norm(), b.ref_speed);
    const double dv = (b.candidate.velocity - b.state.velocity).norm();
    const double dw = (b.candidate.rates - b.state.rates).norm() * b.length;
    b.change = std::max(dv, dw) / (airspeed > 0.0 ? airspeed : 1.0);
    worst = std::max(worst, b.change);
  }
  return worst;
}

void FreeFlight::accept_correction() {
  for (Body& b : free_) b.state = b.candidate;
}

std::string FreeFlight::diverged() const {
  // Bounds far beyond any flight: 10 km/s is the case file's bound on speeds (a unit mistake),
  // and 10^4 rad/s is 95 000 rpm.
  constexpr double kMaxSpeed = 1e4;
  constexpr double kMaxRate = 1e4;
  for (const Body& b : free_) {
    const flight::RigidBodyState& s = b.state;
    const bool finite =
        s.position.allFinite() && s.velocity.allFinite() && s.rates.allFinite() && s.attitude.coeffs().allFinite();
    if (finite && s.velocity.norm() <= kMaxSpeed && s.rates.norm() <= kMaxRate) continue;
    return "free body '" + b.name + "': the flight state diverged (speed " + format_sig(s.velocity.norm(), 3) +
           " m/s, rate " + format_sig(s.rates.norm(), 3) +
           " rad/s); a body much lighter than the air it moves needs motion.free.apparent_mass on, and a fast "
           "mode a smaller time.dt (docs/flight.md, \"Coupling\")";
  }
  return "";
}

void FreeFlight::restore(const std::vector<snapshot::FlightRow>& rows, int last, const std::string& file) {
  history_ = rows;
  for (Body& b : free_) {
    const snapshot::FlightRow* at = nullptr;
    const snapshot::FlightRow* before = nullptr;
    const snapshot::FlightRow* earlier = nullptr;
    for (const snapshot::FlightRow& r : rows) {
      if (r.body != b.name) continue;
      if (r.step == last) at = &r;
      if (r.step == last - 1) before = &r;
      if (r.step == last - 2) earlier = &r;
    }
    if (at == nullptr)
      throw InputError(InputProblem{file, 0, 0, "flight",
                                    "no row of free body '" + b.name + "' at step " + std::to_string(last) +
                                        ", expected the state of every free body at the last snapshot's step"});
    // What record() held after step `last`: its loads and those of the step before, each
    // corrected with the state of the step before it.
    auto state_or_none = [](const snapshot::FlightRow* r) {
      return r == nullptr ? std::optional<flight::RigidBodyState>() : std::optional(flight_state(*r));
    };
    b.state = flight_state(*at);
    b.last = b.state;
    b.aero = corrected(b, flight::Loads{at->force, at->moment}, b.state, state_or_none(before));
    b.have_aero = at->coupled;
    b.have_prev = at->coupled && before != nullptr && before->coupled;
    if (before != nullptr)
      b.aero_prev =
          corrected(b, flight::Loads{before->force, before->moment}, flight_state(*before), state_or_none(earlier));
  }
}

bool FreeFlight::place_at_step(int k, KinematicTree& tree) const {
  for (const Body& b : free_) {
    bool found = false;
    for (const snapshot::FlightRow& r : history_)
      if (r.body == b.name && r.step == k) {
        tree.set_free_state(b.index, frame_of(b, flight_state(r)));
        found = true;
      }
    if (!found) return false;
  }
  return true;
}

flight::ApparentMass apparent_mass(const BodySet& placed, const std::vector<int>& parents, int index,
                                   const Eigen::Vector3d& cg, double density, const kernels::KernelOptions& kernel) {
  flight::ApparentMass out;
  if (!(density > 0.0)) return out;
  // The panels of the body and of every body attached below it.
  std::vector<int> rows;
  for (std::size_t j = 0; j < placed.bodies.size(); ++j) {
    if (static_cast<int>(j) != index && !is_ancestor(parents, index, static_cast<int>(j))) continue;
    const BodyRuntime& rt = placed.bodies[j];
    for (int f = 0; f < rt.mesh.num_faces(); ++f) rows.push_back(rt.offset + f);
  }
  const auto n = static_cast<Eigen::Index>(rows.size());
  Eigen::MatrixX4i faces(n, 4);
  for (Eigen::Index i = 0; i < n; ++i) faces.row(i) = placed.faces.row(rows[static_cast<std::size_t>(i)]);
  const kernels::PanelSet panels = kernels::make_panel_set(placed.vertices, faces);
  Eigen::MatrixXd c, b;
  kernels::potential_influence(panels, panels.centroid, true, kernel, c, &b);
  const Eigen::PartialPivLU<Eigen::Ref<Eigen::MatrixXd>> lu(c);  // in place: C is not needed again

  const FrameState& frame = placed.states[static_cast<std::size_t>(index)];
  const Eigen::Matrix3d& r = frame.pose.rotation;
  const Eigen::Vector3d x_cg = frame.pose.apply(cg);
  // Generalised normals of the six unit motions (body axes): translation along e_j moves the
  // surface at R e_j, rotation about e_j through the CG at (R e_j) x (x - x_cg).
  Eigen::MatrixXd normal(n, 6);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Vector3d nw = panels.normal.row(i).transpose();
    const Eigen::Vector3d arm = panels.centroid.row(i).transpose() - x_cg;
    normal.block<1, 3>(i, 0) = (r.transpose() * nw).transpose();
    normal.block<1, 3>(i, 3) = (r.transpose() * arm.cross(nw)).transpose();
  }
  const Eigen::MatrixXd rhs = -(b * normal);  // sigma_j = W_j . n
  b = Eigen::MatrixXd();
  const Eigen::MatrixXd mu = lu.solve(rhs);
  const Eigen::MatrixXd a = -density * normal.transpose() * panels.area.asDiagonal() * mu;
  const Eigen::Matrix<double, 6, 6> sym = 0.5 * (a + a.transpose());
  out.translation = sym.topLeftCorner<3, 3>();
  out.rotation = sym.bottomRightCorner<3, 3>();
  return out;
}

}  // namespace upanel::solver
