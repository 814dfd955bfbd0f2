#pragma once
// The exit codes of every `psplab` subcommand.

namespace psplab::exit_code {

inline constexpr int ok = 0;
inline constexpr int input = 2;        ///< bad usage or input (a one-line message on stderr)
inline constexpr int unreachable = 3;  ///< a target out of reach, a run that faulted, a missing result
inline constexpr int internal = 4;     ///< a failure no input check foresaw
inline constexpr int not_kept = 5;     ///< psplab serve: the final checkpoint could not be written (the store failed)

}  // namespace psplab::exit_code
