#pragma once
// The exact Euclidean distance transform of a binary grid (Felzenszwalb & Huttenlocher,
// "Distance Transforms of Sampled Functions", Theory of Computing 8, 2012): the squared distance
// is separable, so one pass of the 1-D lower envelope of parabolas down every column and one along
// every row give, in O(cells), each cell's distance to the nearest obstacle cell, measured between
// cell centres in cells. No obstacle at all gives +infinity everywhere.
#include <cstdint>
#include <vector>

namespace mavi::planner {

// `obstacle`: width × height, row-major, non-zero = obstacle. Returns distances in cells.
std::vector<float> euclidean_distance_transform(const std::vector<std::uint8_t>& obstacle,
                                                int width, int height);

}  // namespace mavi::planner
