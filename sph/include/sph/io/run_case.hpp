#pragma once
/// `sph run CASE.toml`: build the scene, step to the end time, write HDF5 snapshots with an XDMF index
/// (open `OUT/snapshots.xdmf` in ParaView), a CSV time series and checkpoints; restart from a checkpoint.
///
/// Output folder:
///   snapshots/step_<n>.h5, snapshots.xdmf     particle fields at every snapshot interval
///   series.csv                               time, step, dt, kinetic, elastic and potential energy, force on
///                                            each recording set
///   checkpoint.h5                            the latest checkpoint (replaced atomically)
///   checkpoint_failure.h5                    the last good state when the run stops on an invalid state
/// The particle spacing is `dx` of the chosen tier table; the keys `case` and `[check]` belong to the
/// verification harness and are ignored here.
#include <sph/io/case_file.hpp>
#include <sph/scheme/simulation.hpp>

#include <filesystem>
#include <functional>
#include <optional>
#include <string>

namespace sph::io {

struct RunOptions {
  std::filesystem::path out_dir = "out";
  std::string tier = "full";                     ///< which [tiers.*] table gives dx
  std::optional<std::filesystem::path> restart;  ///< continue from this checkpoint
  std::optional<double> end_time;                ///< override [time] end (e.g. to stop early)
  bool quiet = false;
};

/// Run a case file; returns the number of steps taken. Throws CaseFileError for bad input, SimulationError
/// (after writing checkpoint_failure.h5) for an invalid state.
std::int64_t run_case(const std::filesystem::path& case_file, const RunOptions& opt);

/// Checkpoint a simulation / restore one (fields by name; sizes must match the scene built from the file).
template <int Dim>
void save_checkpoint(const std::filesystem::path& path, Simulation<Dim>& sim, const std::string& case_text);
template <int Dim>
void load_checkpoint(const std::filesystem::path& path, Simulation<Dim>& sim, const std::string& case_text);

}  // namespace sph::io
