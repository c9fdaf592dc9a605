// Learning curves: Records as CSV. One header row, one row per record; doubles printed with
// 17 significant digits (round-trip exact), NaN as "nan".
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "crawler/learn/learner.hpp"
#include "crawler/learn/method.hpp"

namespace crawler::learn {

// "env_steps,eval_mean,eval_std,eval_env_steps,iteration,best_value,population_mean,ess_mean,
//  ess_min,experience,guard_excluded,episodes,faulted_episodes,eval_faulted,fell_episodes,
//  eval_fell" (training episodes and faulted ones so far; faulted episodes of the record's
//  evaluation; the same two for falls, env/episode.hpp's fall rule), then the method's own
//  diagnostic columns (MethodInfo::diagnostics); the diagnostics between best_value and
//  episodes are the shared ones (learn/method.hpp: sharedDiagnostics()).
std::string curveCsvHeader(const MethodInfo& method);
std::string curveCsvRow(const Record& r);
void writeCurveCsv(std::ostream& out, const std::vector<Record>& records,
                   const MethodInfo& method);
// Writes the whole curve to `path` atomically (temp file + rename).
void writeCurveCsvFile(const std::string& path, const std::vector<Record>& records,
                       const MethodInfo& method);

}  // namespace crawler::learn
