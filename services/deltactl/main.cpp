// deltactl: the command-line client of the Delta time-jerk planning system.
//   deltactl <command> [flags]    (deltactl <command> --help for its flags)

#include <iostream>
#include <string>

#include "commands.hpp"
#include "planning/json.hpp"

namespace {

struct Command {
  const char* name;
  int (*run)(const delta::deltactl::Words&);
  const char* summary;
};

// The dispatch table: one line per command.
const Command kCommands[] = {
    {"ik", delta::deltactl::cmd_ik, "inverse kinematics: joint angles of a platform point"},
    {"fk", delta::deltactl::cmd_fk, "forward kinematics: platform point of joint angles"},
    {"plan", delta::deltactl::cmd_plan, "plan a time-jerk optimal trajectory"},
    {"verify", delta::deltactl::cmd_verify, "check a plan or trajectory CSV against the limits"},
    {"study", delta::deltactl::cmd_study, "the paper's comparative study (benchmarks, trajectory)"},
    {"report", delta::deltactl::cmd_report, "figures and tables from a plan, study or execution"},
    {"execute", delta::deltactl::cmd_execute,
     "run a plan on the executor (simulated robot) over DDS"},
    {"pick-stream", delta::deltactl::cmd_pick_stream,
     "pick objects from a moving belt with the running system (belt, planner, executor)"},
};

void print_usage(std::ostream& os) {
  os << "usage: deltactl <command> [flags]   (deltactl <command> --help)\ncommands:\n";
  for (const Command& c : kCommands) os << "  " << c.name << "\t" << c.summary << "\n";
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    print_usage(std::cerr);
    return 2;
  }
  const std::string name = argv[1];
  if (name == "--help" || name == "-h" || name == "help") {
    print_usage(std::cout);
    return 0;
  }
  const delta::deltactl::Words words(argv + 2, argv + argc);
  for (const Command& c : kCommands)
    if (name == c.name) return c.run(words);
  for (const std::string& w : words)
    if (w == "--json") {
      delta::planning::JsonWriter j;
      j.begin_object()
          .member("status", "invalid_argument")
          .member("message", "unknown command '" + name + "' (deltactl --help lists them)")
          .end_object();
      std::cout << j.str() << "\n";
      return 2;
    }
  std::cerr << "deltactl: unknown command '" << name << "'\n";
  print_usage(std::cerr);
  return 2;
}
