// Writes the seed corpora of the fuzz harnesses into <dir>/{requests,config,plan_file,csv}:
// valid encodings of every request type (the type byte first, as fuzz_requests reads them), the
// task configs of deploy/config, and the plan.yaml and (the head of) trajectory.csv of a small
// plan made here. Usage: fuzz_seeds <dir> <repo>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "dds/bounded.hpp"
#include "dds/convert.hpp"
#include "dds/exec_convert.hpp"
#include "dds/island_convert.hpp"
#include "ExecutionPubSubTypes.h"
#include "IslandPubSubTypes.h"
#include "KinematicsPubSubTypes.h"
#include "planning/belt_pick.hpp"
#include "planning/config.hpp"
#include "planning/pick.hpp"
#include "planning/plan_io.hpp"
#include "planning/planner.hpp"
#include "planning/problem.hpp"
#include "PlanPubSubTypes.h"
#include "client/convert.hpp"

namespace fs = std::filesystem;
using namespace delta;

namespace {

template <class PubSub>
void write_sample(const fs::path& dir, const std::string& name, std::uint8_t kind,
                  typename PubSub::type sample) {
  PubSub ps;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(ps.getSerializedSizeProvider(&sample)());
  if (!ps.serialize(&sample, &payload)) throw std::runtime_error("cannot encode " + name);
  std::ofstream out(dir / name, std::ios::binary);
  out.put(static_cast<char>(kind));
  out.write(reinterpret_cast<const char*>(payload.data), payload.length);
}

idl::RequestHeader header() {
  idl::RequestHeader h;
  // the client id format: label#<GUID prefix, 24 hex>#<32 hex>
  h.client_id(
      "seed#010f03040506070809"
      "0a0b0c#000102030405060708090a0b0c0d0e0f");
  h.request_id(1);
  return h;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::cerr << "usage: fuzz_seeds <dir> <repo>\n";
    return 2;
  }
  const fs::path dir = argv[1];
  const fs::path repo = argv[2];
  for (const char* d : {"requests", "config", "plan_file", "csv"}) fs::create_directories(dir / d);

  const planning::TaskConfig cfg =
      planning::load_config((repo / "deploy/config/paper.yaml").string());
  const planning::Baseline base = planning::compute_baseline(cfg);

  // requests
  planning::PlanOptions po;
  po.algorithm.population = 8;
  idl::PlanRequest plan = client::plan_request(cfg, po, 0);
  plan.header(header());
  write_sample<idl::PlanRequestPubSubType>(dir / "requests", "plan", 0, plan);
  {  // a belt pick (PlanRequest.belt) on a stream
    planning::TaskConfig pick = planning::named_task("standard-cycle");
    planning::BeltPickRequest b;
    b.pick = pick.pick;
    b.object.id = 1;
    b.object.position_m = pick.pick.pick_m + Vec3(-0.26, 0, 0);
    b.object.velocity_m_s = Vec3(0.2, 0, 0);
    b.start_m = pick.pick.place_m;
    idl::PlanRequest belt = client::pick_request(pick, b, "seed-stream");
    belt.header(header());
    write_sample<idl::PlanRequestPubSubType>(dir / "requests", "belt", 0, belt);
  }

  idl::KinematicsRequest kin;
  kin.header(header());
  kin.geometry(delta::dds::to_idl(cfg.geometry));
  kin.limits(delta::dds::to_idl(cfg.limits));
  kin.op(idl::KINEMATICS_IK);
  kin.inputs().push_back(delta::dds::to_idl(cfg.key_points.front()));
  write_sample<idl::KinematicsRequestPubSubType>(dir / "requests", "ik", 1, kin);
  kin.op(idl::KINEMATICS_FK);
  write_sample<idl::KinematicsRequestPubSubType>(dir / "requests", "fk", 1, kin);
  kin.op(idl::KINEMATICS_VERIFY);
  kin.inputs().clear();
  kin.trajectory(delta::dds::to_idl_trajectory(cfg.key_points, base.intervals_s));
  write_sample<idl::KinematicsRequestPubSubType>(dir / "requests", "verify", 1, kin);

  sim::ExecutionPlan ep;
  ep.geometry = cfg.geometry;
  ep.key_points_m = cfg.key_points;
  ep.intervals_s = base.intervals_s;
  ep.limits = cfg.limits;
  idl::ExecuteRequest ex = exec::make_request(ep, 1.0);
  ex.header(header());
  write_sample<idl::ExecuteRequestPubSubType>(dir / "requests", "execute", 2, ex);
  {  // a chained belt pick: the executor's other kind of plan
    planning::TaskConfig bc = planning::named_task("standard-cycle");
    bc.optimizer.population = 8;
    bc.optimizer.iterations = 2;
    planning::BeltPickRequest br;
    br.pick = bc.pick;
    br.object.id = 1;
    br.object.position_m = bc.pick.pick_m + Vec3(-0.26, 0, 0);
    br.object.velocity_m_s = Vec3(0.2, 0, 0);
    br.start_m = bc.pick.place_m;
    sim::ExecutionPlan bp;
    bp.geometry = bc.geometry;
    bp.limits = bc.limits;
    bp.belt_pick = planning::plan_belt_pick(bc, br);
    idl::ExecuteRequest bx = exec::make_request(bp, 1.0, 1000.0, 0.5, "", false, "chain-1");
    bx.header(header());
    write_sample<idl::ExecuteRequestPubSubType>(dir / "requests", "execute_belt_pick", 2, bx);
  }

  idl::CancelRequest cancel;
  cancel.header(header());
  cancel.target_request_id(1);
  write_sample<idl::CancelRequestPubSubType>(dir / "requests", "cancel", 3, cancel);
  idl::StopRequest stop;
  stop.header(header());
  stop.target_request_id(1);
  write_sample<idl::StopRequestPubSubType>(dir / "requests", "stop", 4, stop);

  optim::IslandTask task;
  task.generations = 2;
  task.total_iterations = cfg.optimizer.iterations;
  idl::IslandTask it =
      delta::dds::to_idl_task(delta::dds::str(header().client_id()) + "/1", "w1", plan.task(), base, task);
  it.header(header());
  write_sample<idl::IslandTaskPubSubType>(dir / "requests", "island", 5, it);
  it.resident(true);
  write_sample<idl::IslandTaskPubSubType>(dir / "requests", "island-resident", 5, it);

  // configs
  for (const auto& e : fs::directory_iterator(repo / "deploy/config"))
    if (e.path().extension() == ".yaml")
      fs::copy_file(e.path(), dir / "config" / e.path().filename(),
                    fs::copy_options::overwrite_existing);

  // a plan folder: plan.yaml and the head of trajectory.csv
  planning::TaskConfig small = cfg;
  small.optimizer.population = 8;
  small.optimizer.iterations = 2;
  const planning::PlanResult r = planning::plan(small);
  const fs::path tmp = dir / "plan.tmp";
  fs::remove_all(tmp);
  fs::create_directories(tmp);
  planning::write_plan_dir(tmp.string(), r, small);
  fs::copy_file(tmp / "plan.yaml", dir / "plan_file/plan.yaml",
                fs::copy_options::overwrite_existing);
  {
    std::ifstream in(tmp / "trajectory.csv");
    std::ofstream out(dir / "csv/trajectory.csv");
    std::string line;
    for (int i = 0; i < 40 && std::getline(in, line); ++i) out << line << '\n';
  }
  fs::remove_all(tmp);
  std::cout << "seeds written to " << dir << "\n";
  return 0;
}
