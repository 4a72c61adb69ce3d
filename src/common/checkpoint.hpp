// What a checkpoint belongs to, and whether a file is one. A checkpoint restarts only the run that wrote it:
// it records that run's definition (the scene's physics and the method's resolution and schemes, as option
// names and values), and a restart under another definition is refused, naming the first difference. What may
// change on a restart is what is not in the definition: -t_end, output cadences, the time-step rule, solver
// options, -max_steps.
//
// A restart file is checked on rank 0 with the HDF5 library alone before the ranks read it together: that it
// is an HDF5 file, a dcflow checkpoint (not a snapshot), that every dataset reads whole (not truncated) and
// holds finite numbers (a NaN state is a bad checkpoint, never a last good state to write back).
#pragma once
#include "common/compat.hpp"
#include <string>
#include <utility>
#include <vector>

namespace dcflow {

// Option name -> value as text, in a fixed order.
struct Definition {
  std::vector<std::pair<std::string, std::string>> items;
  void Add(const std::string &option, const std::string &value) { items.emplace_back(option, value); }
  void Add(const std::string &option, double value);
  std::string Text() const; // one "option value" line each
};

// The root attributes that mark a checkpoint and carry the definition.
inline constexpr const char *kCheckpointKind = "dcflow_file", *kCheckpointDefinition = "run_definition";

// Collective. An input error ("option -restart: ...") naming path and what is wrong with it, or with its
// definition against def.
PetscErrorCode CheckpointValidate(MPI_Comm comm, const std::string &path, const Definition &def);

} // namespace dcflow
