#pragma once
// The sequence bounds of the IDL contract, checked on what a service or a client receives.
// Fast CDR does not check a sequence's bound when it decodes a sample (a sample only has to fit
// the reader's preallocated payload, the type's maximum size), so a sample from another writer
// can carry, say, 500 key points in a sequence bound at 64 while the whole sample still fits.
// Each function returns "" when every sequence is within its bound, else the first one that is
// not, named by its IDL path with its length and its bound (docs/dds.md, "Sizes").

#include <string>

#include "Belt.h"
#include "Execution.h"
#include "Island.h"
#include "Kinematics.h"
#include "Plan.h"

namespace delta::dds {

std::string bound_problem(const idl::PlanRequest& r);
std::string bound_problem(const idl::PlanReply& r);
std::string bound_problem(const idl::KinematicsRequest& r);
std::string bound_problem(const idl::KinematicsReply& r);
std::string bound_problem(const idl::ExecuteRequest& r);
std::string bound_problem(const idl::ExecutionStatus& r);
std::string bound_problem(const idl::IslandTask& r);
std::string bound_problem(const idl::IslandResult& r);
std::string bound_problem(const idl::BeltObject& r);

}  // namespace delta::dds
