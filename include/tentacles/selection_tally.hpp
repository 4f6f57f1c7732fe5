#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace tentacles {

/// Where in a step a prerequisite eliminates candidates.
enum class SelectionStage {
  prerequisite,  // spec §6's prerequisite selection: every candidate the step checks (CandidateChecks)
  look_ahead,    // beyond the thesis, at final selection: only a feasible candidate about to be chosen, in
                 // order of cost, for checks too costly for every candidate (the dead-end look-ahead)
};
std::string_view to_string(SelectionStage stage);

/// Why a prerequisite eliminates a candidate, by name.
struct EliminationReason {
  std::string name;    // a key of the output files: lower-case letters, digits and '_', e.g. "obstacle"
  std::string phrase;  // what follows its count in messages, e.g. "by obstacles" in "81 by obstacles"
};
inline bool operator==(const EliminationReason& a, const EliminationReason& b) {
  return a.name == b.name && a.phrase == b.phrase;
}

/// Throws InvalidArgument naming `field` and the bad name or phrase.
void validate(const EliminationReason& reason, std::string_view field);

struct ReasonCount {
  EliminationReason reason;
  SelectionStage stage = SelectionStage::prerequisite;
  int count = 0;  // candidates eliminated for it
};
inline bool operator==(const ReasonCount& a, const ReasonCount& b) {
  return a.reason == b.reason && a.stage == b.stage && a.count == b.count;
}

/// How a step's candidates fared, per reason by name (as Nav2 DWB's IllegalTrajectoryTracker does): what
/// every message and output file about a step's eliminations is built from. A candidate is counted once, for
/// the first prerequisite that eliminates it; those that pass the prerequisite selection are `feasible`, and
/// a look-ahead may still pass a feasible one over.
struct SelectionTally {
  int candidates = 0;                // the step's
  int feasible = 0;                  // checked candidates that passed the prerequisite selection
  std::vector<ReasonCount> reasons;  // in the order the step checks them, each name once

  /// Candidates eliminated for the reason of this name; 0 for a name that none of the step's prerequisites
  /// gives.
  int count(std::string_view name) const;
  /// Candidates eliminated at a stage, over all its reasons.
  int eliminated(SelectionStage stage) const;
  /// Counts one more candidate for the reason of this name. Throws std::logic_error for a name not in
  /// `reasons`: a prerequisite gave a reason that it does not declare.
  void add(std::string_view name);

  /// The stage's counts in words, every reason of it: "81 by obstacles, 0 by boundaries, 0 off the map".
  std::string describe(SelectionStage stage = SelectionStage::prerequisite) const;
  /// Why a step that chose nothing stopped, with the counts; `step` (from 0) names the step when given:
  /// "every one of the 81 tentacles is blocked at step 3 (81 by obstacles, 0 by boundaries, 0 off the map):
  /// stopping", or "all 2 feasible tentacles lead into dead ends, the other 79 are blocked (...): stopping".
  std::string blocked_message(std::optional<int> step = std::nullopt) const;
};
inline bool operator==(const SelectionTally& a, const SelectionTally& b) {
  return a.candidates == b.candidates && a.feasible == b.feasible && a.reasons == b.reasons;
}
inline bool operator!=(const SelectionTally& a, const SelectionTally& b) {
  return !(a == b);
}

}  // namespace tentacles
