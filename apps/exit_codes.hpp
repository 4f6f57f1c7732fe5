#pragma once

namespace tentacles::cli {

// Exit codes of the `tentacles` tool; the README lists them.
inline constexpr int kExitOk = 0;
inline constexpr int kExitInternal = 1;            // a bug or an unexpected failure
inline constexpr int kExitBadInput = 2;            // bad option, file or value
inline constexpr int kExitDestinationInvalid = 3;  // destination off the map or not free for the robot
inline constexpr int kExitStartInvalid = 3;        // start off the map, or the footprint collides there
inline constexpr int kExitAllBlocked = 4;          // every tentacle eliminated
inline constexpr int kExitNotArrived = 5;          // iteration cap or no progress
inline constexpr int kExitTruePathCollided = 6;    // simulate: arrived, but the driven path collides
inline constexpr int kExitInterrupted = 130;       // stopped by a signal; nothing written

}  // namespace tentacles::cli
