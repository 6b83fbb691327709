#pragma once
// How finely the traffic loops (cone graphs, layerings, overlap scan, model step) split over a
// common::ChunkPool: one threshold for all, so a scene goes on threads at the same size
// everywhere.
#include <cstddef>

namespace mast::dynamics::traffic {

/// Vehicles (or drivers) per chunk below which a loop over them stays on the calling thread:
/// below it, handing a chunk to a worker costs about as much as the chunk's work.
inline constexpr std::size_t kMinVehiclesPerChunk = 256;

}  // namespace mast::dynamics::traffic
