#include "solver/free_flight.hpp"

#include <cmath>

#include "common/errors.hpp"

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

flight::RigidBodyState FreeFlight::state_of(const snapshot::FlightRow& row) {
  flight::RigidBodyState s;
  s.position = row.position;
  s.velocity = row.velocity;
  s.attitude = Eigen::Quaterniond(row.attitude(0), row.attitude(1), row.attitude(2), row.attitude(3));
  s.rates = row.rates;
  return s;
}

FreeFlight::FreeFlight(const std::vector<BodySpec>& bodies) {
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
        false};
    const Pose pose = pose_from_placement(spec.placement);
    b.state.attitude = Eigen::Quaterniond(pose.rotation).normalized();
    const Eigen::Vector3d arm = pose.rotation * f.cg;
    b.state.position = pose.translation + arm;
    b.state.rates = f.rates;
    b.state.velocity = spec.motion.velocity + (pose.rotation * f.rates).cross(arm);
    free_.push_back(std::move(b));
  }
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

std::vector<snapshot::FlightRow> FreeFlight::record(int k, double t, const std::vector<Resultant>& resultants,
                                                    const std::vector<FrameState>& states,
                                                    const std::vector<int>& parents, bool coupled) {
  std::vector<snapshot::FlightRow> rows;
  for (Body& b : free_) {
    // The loads on the free body and on every body whose chain of parents reaches it, carried
    // to its CG: M_cg = M_o + (x_o - x_cg) x F.
    Eigen::Vector3d force = Eigen::Vector3d::Zero(), moment = Eigen::Vector3d::Zero();
    for (std::size_t j = 0; j < resultants.size(); ++j) {
      int q = static_cast<int>(j);
      while (q >= 0 && q != b.index) q = parents[static_cast<std::size_t>(q)];
      if (q != b.index) continue;
      force += resultants[j].force;
      moment += resultants[j].moment + (states[j].pose.translation - b.state.position).cross(resultants[j].force);
    }
    const Eigen::Matrix3d r = b.state.attitude.toRotationMatrix();
    b.aero_prev = b.aero;
    b.have_prev = b.have_aero && coupled;
    b.aero = flight::Loads{force, r.transpose() * moment};
    b.have_aero = coupled;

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
    row.load_factor = flight::load_factor(b.dynamics.mass_properties(), b.state, force + r * b.thrust_force);
    row.force = b.aero.force;
    row.moment = b.aero.moment;
    row.coupled = coupled;
    rows.push_back(std::move(row));
  }
  return rows;
}

void FreeFlight::advance(double t, double dt) {
  for (Body& b : free_) {
    const flight::Loads a = b.have_aero ? b.aero : flight::Loads{};
    const flight::Loads a0 = b.have_prev ? b.aero_prev : a;
    const flight::LoadsFunction loads = [&](double ts, const flight::RigidBodyState& s) {
      const double x = (ts - t) / dt;
      flight::Loads l;
      l.force = a.force + x * (a.force - a0.force) + s.attitude.toRotationMatrix() * b.thrust_force;
      l.moment = a.moment + x * (a.moment - a0.moment) + b.thrust_moment;
      return l;
    };
    b.state = b.dynamics.step(t, dt, b.state, loads);
  }
}

void FreeFlight::restore(const std::vector<snapshot::FlightRow>& rows, int last, const std::string& file) {
  history_ = rows;
  for (Body& b : free_) {
    const snapshot::FlightRow* at = nullptr;
    const snapshot::FlightRow* before = nullptr;
    for (const snapshot::FlightRow& r : rows) {
      if (r.body != b.name) continue;
      if (r.step == last) at = &r;
      if (r.step == last - 1) before = &r;
    }
    if (at == nullptr)
      throw InputError(InputProblem{file, 0, 0, "flight",
                                    "no row of free body '" + b.name + "' at step " + std::to_string(last) +
                                        ", expected the state of every free body at the last snapshot's step"});
    b.state = state_of(*at);
    b.aero = flight::Loads{at->force, at->moment};
    b.have_aero = at->coupled;
    b.have_prev = at->coupled && before != nullptr && before->coupled;
    if (before != nullptr) b.aero_prev = flight::Loads{before->force, before->moment};
  }
}

bool FreeFlight::place_at_step(int k, KinematicTree& tree) const {
  for (const Body& b : free_) {
    bool found = false;
    for (const snapshot::FlightRow& r : history_)
      if (r.body == b.name && r.step == k) {
        tree.set_free_state(b.index, frame_of(b, state_of(r)));
        found = true;
      }
    if (!found) return false;
  }
  return true;
}

}  // namespace upanel::solver
