// ddmesh: a run's output folder: made ready for a new run, or checked to go on with one.
#pragma once

#include <filesystem>
#include <string>

namespace ddmesh {

// The file a run keeps its last checkpoint in, inside its folder.
constexpr const char* kCheckpointFile = "checkpoint.ddmc";

// Makes `dir` ready for a new run: created, or (with `force`) emptied of a previous ddmesh
// run's files, and probed for writing. Throws InputError for a folder that holds anything
// else, or a previous run without `force`, or one that cannot be written.
void prepare_output_folder(const std::filesystem::path& dir, bool force);

// Throws InputError unless `dir` holds a ddmesh run with a checkpoint to resume from.
void check_resumable(const std::filesystem::path& dir);

// Removes the temporaries of writes that a killed run left in `dir`, frames/ and png/
// (is_atomic_temporary), before a resume writes there again.
void remove_interrupted_writes(const std::filesystem::path& dir);

// The whole file; throws InputError naming it when it cannot be read.
std::string read_text_file(const std::filesystem::path& path);

}  // namespace ddmesh
