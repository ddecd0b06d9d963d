#include "sinew/model/ClosestName.h"

#include <algorithm>

#include "sinew/io/Document.h"

namespace sinew::model {

int editDistance(const std::string& a0, const std::string& b0) {
    const std::string a = io::toLower(a0), b = io::toLower(b0);
    std::vector<int> prev(b.size() + 1), cur(b.size() + 1);
    for (size_t j = 0; j <= b.size(); ++j) prev[j] = static_cast<int>(j);
    for (size_t i = 1; i <= a.size(); ++i) {
        cur[0] = static_cast<int>(i);
        for (size_t j = 1; j <= b.size(); ++j)
            cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1,
                               prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
        std::swap(prev, cur);
    }
    return prev[b.size()];
}

std::string closestName(const std::string& name, const std::vector<std::string>& candidates) {
    std::string best;
    int bestDistance = 1 << 30;
    for (const auto& c : candidates) {
        const int d = editDistance(name, c);
        if (d < bestDistance) {
            bestDistance = d;
            best = c;
        }
    }
    const int limit = std::max<int>(2, static_cast<int>(name.size()) / 3);
    return bestDistance <= limit ? best : std::string();
}

}  // namespace sinew::model
