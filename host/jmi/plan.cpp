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

std::vector<Injection> place_tags(std::vector<Injection> tags, const std::vector<int>& lengths,
                                  int fps) {
  for (auto& t : tags) {
    if (t.utterance < 0 || t.utterance >= static_cast<int>(lengths.size()))
      throw InputError("a gesture tag names utterance " + std::to_string(t.utterance) + " of " +
                       std::to_string(lengths.size()));
    if (t.clip_frames < 1) throw InputError("a gesture clip has no frames");
    t.s_star = clip_start(t.word_start, t.word_end, t.clip_frames, fps);
    t.e_star = t.s_star + t.clip_frames;
    t.begin = std::max(t.s_star, 0);
    t.end = std::min(t.e_star, lengths[t.utterance]);
  }
  // Utterance-major, then s*; stable so equal starts keep the order the tags were given.
  std::stable_sort(tags.begin(), tags.end(), [](const Injection& a, const Injection& b) {
    return a.utterance != b.utterance ? a.utterance < b.utterance : a.s_star < b.s_star;
  });
  return tags;
}

}  // namespace sigcl::jmi
