#pragma once
// The metadata rank 0 stores before a sweep's rows: the object, the hand
// (tables `objects`, `hands`) and the build with all its parameters (table
// `builds`, state "running" until the sweep's last row is written).
#include "build_plan.h"
#include "graspx/database/experience_db.h"

namespace graspx::experience::internal {

/// Upserts the object and hand of `job`.
void RecordJob(database::ExperienceDb& db, const PlanJob& job);

/// Upserts the build of `sweep` with state "running".
void RecordSweep(database::ExperienceDb& db, const BuildPlan& plan, const Sweep& sweep);

}  // namespace graspx::experience::internal
