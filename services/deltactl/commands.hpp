#pragma once
// deltactl's commands. Each takes the words after its name and returns the process exit code.
// To add a command: declare it here (one line), list it in kCommands in main.cpp (one line) and
// add its cmd_<name>.cpp to CMakeLists.txt.

#include <string>
#include <vector>

namespace delta::deltactl {

using Words = std::vector<std::string>;

int cmd_ik(const Words& args);       ///< inverse kinematics of a point
int cmd_fk(const Words& args);       ///< forward kinematics of joint angles
int cmd_plan(const Words& args);     ///< plan a trajectory (offline with --local)
int cmd_verify(const Words& args);   ///< check a plan or trajectory CSV against the limits
int cmd_study(const Words& args);    ///< the paper's comparative study (cmd_study.cpp)
int cmd_report(const Words& args);   ///< figures and tables from plan/study/execution output
int cmd_execute(const Words& args);  ///< run a plan on the executor over DDS (cmd_execute.cpp)
int cmd_pick_stream(const Words& args);  ///< picks from a moving belt over DDS (cmd_pick_stream.cpp)

}  // namespace delta::deltactl
