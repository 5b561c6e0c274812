// `deltactl ik|fk|verify --remote`: the kinematics service over DDS (client library).

#include "remote.hpp"
#include "remote_session.hpp"

namespace delta::deltactl {

RemoteKinematics remote_ik(const DeltaGeometry& g, const std::vector<Vec3>& points_m,
                           const RemoteOptions& remote) {
  Session session(remote.domain);  // SIGINT/SIGTERM end the wait (exit 130)
  return session.client().ik(g, points_m,
                             session.call(remote.timeout_s, remote.discovery_timeout_s));
}

RemoteKinematics remote_fk(const DeltaGeometry& g, const std::vector<Vec3>& joints_rad,
                           const RemoteOptions& remote) {
  Session session(remote.domain);
  return session.client().fk(g, joints_rad,
                             session.call(remote.timeout_s, remote.discovery_timeout_s));
}

RemoteKinematics remote_verify(const DeltaGeometry& g, const planning::JointLimits& limits,
                               const std::vector<Vec3>& key_points_m,
                               const std::vector<double>& intervals_s, double dense_step_s,
                               const RemoteOptions& remote) {
  Session session(remote.domain);
  return session.client().verify(g, limits, key_points_m, intervals_s, dense_step_s,
                                 session.call(remote.timeout_s, remote.discovery_timeout_s));
}

}  // namespace delta::deltactl
