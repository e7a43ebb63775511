#include "host/jmi/plan.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

#include "host/common/error.h"

namespace sigcl::jmi {

int clip_start(double word_start, double word_end, int clip_frames, int fps) {
  const double mid = fps * (word_start + word_end) / 2;
  return static_cast<int>(std::floor(mid + 0.5)) - clip_frames / 2;
}

std::vector<Placement> place_tags(const std::vector<TagRequest>& tags,
                                  const std::vector<int>& lengths, int fps) {
  std::vector<Placement> out;
  for (const auto& t : tags) {
    if (t.utterance < 0 || t.utterance >= static_cast<int>(lengths.size()))
      throw InputError("a gesture tag names utterance " + std::to_string(t.utterance) +
                       " of " + std::to_string(lengths.size()));
    if (t.clip_frames < 1) throw InputError("a gesture clip has no frames");
    Placement p;
    p.tag = t;
    p.s_star = clip_start(t.word_start, t.word_end, t.clip_frames, fps);
    p.e_star = p.s_star + t.clip_frames;
    p.begin = std::max(p.s_star, 0);
    p.end = std::min(p.e_star, lengths[t.utterance]);
    out.push_back(p);
  }
  // Utterance-major, then s*; stable so equal starts keep the order the tags were given.
  std::stable_sort(out.begin(), out.end(), [](const Placement& a, const Placement& b) {
    return a.tag.utterance != b.tag.utterance ? a.tag.utterance < b.tag.utterance
                                              : a.s_star < b.s_star;
  });
  return out;
}

}  // namespace sigcl::jmi
