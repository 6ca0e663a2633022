// triangulate(): which engine is the outlier of a signal, from the pairwise band verdicts.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "zmpctl/compare/compare.hpp"

namespace zmpctl::compare {

namespace {

std::string seconds(double t) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f s", t);
  return buf;
}

std::string join_and(const std::vector<std::string>& v) {
  std::string out;
  for (std::size_t i = 0; i < v.size(); ++i) out += (i == 0 ? "" : i + 1 == v.size() ? " and " : ", ") + v[i];
  return out;
}

}  // namespace

Triangulation triangulate(const std::string& signal, const std::vector<std::string>& engines,
                          const std::vector<PairResult>& pairs) {
  Triangulation t;
  t.signal = signal;
  const auto is_engine = [&](const std::string& n) {
    return std::find(engines.begin(), engines.end(), n) != engines.end();
  };
  std::vector<const PairResult*> mine;
  for (const auto& p : pairs)
    if (p.signal == signal && is_engine(p.a) && is_engine(p.b)) mine.push_back(&p);
  for (const PairResult* p : mine)
    for (const std::string* n : {&p->a, &p->b})
      if (std::find(t.engines.begin(), t.engines.end(), *n) == t.engines.end()) t.engines.push_back(*n);
  if (t.engines.size() < 3) {
    t.engines.clear();
    return t;  // verdict "": nothing to triangulate
  }
  // The pairs that left their band, in the order they did.
  std::vector<const PairResult*> split;
  for (const PairResult* p : mine)
    if (!p->band.agree()) split.push_back(p);
  std::sort(split.begin(), split.end(),
            [](const PairResult* x, const PairResult* y) { return x->band.first_exit_t_s < y->band.first_exit_t_s; });
  std::vector<std::string> history;
  for (const PairResult* p : split)
    history.push_back(p->a + " vs " + p->b + " from " + seconds(p->band.first_exit_t_s));
  if (split.empty()) {
    t.verdict = "agree";
    t.detail = "every pair of " + join_and(t.engines) + " stays within its band";
    return t;
  }
  t.from_t_s = split.front()->band.first_exit_t_s;
  if (split.size() == mine.size()) {
    t.verdict = "all differ";
    t.detail = "every pair left its band: " + join_and(history);
    return t;
  }
  for (const std::string& x : t.engines) {
    // x is the outlier if the pairs that split are exactly x's pairs (and x has a pair with
    // every other engine): the others agree among themselves and each disagrees with x.
    std::size_t with_x = 0;
    bool only_x = true;
    for (const PairResult* p : mine) with_x += (p->a == x || p->b == x) ? 1 : 0;
    for (const PairResult* p : split) only_x = only_x && (p->a == x || p->b == x);
    if (only_x && split.size() == with_x && with_x + 1 == t.engines.size()) {
      t.verdict = "outlier";
      t.outlier = x;
      std::vector<std::string> others;
      for (const auto& e : t.engines)
        if (e != x) others.push_back(e);
      t.detail = x + " leaves the others from " + seconds(t.from_t_s) + " (" + join_and(history) + "); " +
                 join_and(others) + " agree within their band";
      return t;
    }
  }
  t.verdict = "inconclusive";
  std::vector<std::string> agreeing;
  for (const PairResult* p : mine)
    if (p->band.agree()) agreeing.push_back(p->a + " vs " + p->b);
  t.detail = "no single outlier: " + join_and(history) + " left their bands, while " + join_and(agreeing) +
             " agree (an engine between the others)";
  return t;
}

}  // namespace zmpctl::compare
