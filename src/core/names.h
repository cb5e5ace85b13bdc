// Suggestions for a mistyped name (a command, an option, a planner): the nearest known one by
// edit distance, as " (did you mean 'X'?)", when one is close.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace urplan {

// Insertions, deletions, substitutions and neighbour swaps that turn a into b.
std::size_t EditDistance(const std::string& a, const std::string& b);

// " (did you mean 'X'?)" for the nearest of `names` within a quarter of the word's length (at
// least 1 edit), else "".
std::string DidYouMean(const std::string& word, const std::vector<std::string>& names);

}  // namespace urplan
