#pragma once
// Markdown and CSV writers for a study Result.

#include <ostream>
#include <string>

#include "study/study.hpp"

namespace delta::study {

/// Markdown report: settings, one table per problem (mean, std, best, median, worst,
/// evaluations, feasible runs, Wilcoxon p and wins/losses of the reference), the paper's
/// Table 4 layout (p of the reference vs each contender per problem), and Friedman mean ranks
/// (those two only with two contenders or more).
/// `title` heads the document; `command` (if not empty) is quoted as the command that made it.
void write_markdown(std::ostream& os, const Result& r, const std::string& title,
                    const std::string& command);

/// runs.csv: problem,contender,run,seed,value,feasible,evaluations
void write_runs_csv(std::ostream& os, const Result& r);

/// summary.csv: problem,contender,mean,std,best,median,worst,mean_evaluations,feasible_runs,
/// w_plus,w_minus,p_vs_reference,reference_wins,reference_losses,friedman_mean_rank
/// (friedman_mean_rank is nan with a single contender).
void write_summary_csv(std::ostream& os, const Result& r);

/// curves.csv: problem,contender,row,mean_evaluations,mean_best,median_best (over runs; the
/// convergence curves of the paper's Figures 5 and 8).
void write_curves_csv(std::ostream& os, const Result& r);

/// Writes report.md, runs.csv, summary.csv and curves.csv into `dir` (created if missing).
/// Throws std::runtime_error naming the file that could not be written.
void write_all(const std::string& dir, const Result& r, const std::string& title,
               const std::string& command);

}  // namespace delta::study
