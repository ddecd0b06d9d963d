#pragma once
// "Did you mean" hints: the candidate nearest to a misspelt name.
#include <string>
#include <vector>

namespace sinew::model {

// Edit (Levenshtein) distance, ignoring case.
int editDistance(const std::string& a, const std::string& b);

// The candidate with the smallest edit distance to name, or "" when even that one is too
// far to be a misspelling (more than max(2, name length / 3) edits).
std::string closestName(const std::string& name, const std::vector<std::string>& candidates);

}  // namespace sinew::model
