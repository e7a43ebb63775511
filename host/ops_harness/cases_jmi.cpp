// Harness cases for jmi_blend: a scalar reference written from docs/sampling.md's JMI rules
// (tags, not the plan), so it checks JmiPlanBuilder's cropping and ordering too. Elements the
// rules do not edit must come back bit-identical.
#include <algorithm>
#include <cmath>
#include <cstring>

#include "host/ops/jmi.h"
#include "host/ops_harness/case_support.h"

namespace sigcl::ops {
namespace {

constexpr int kJ = motion::kJoints, kRot = 6 * motion::kJoints;
constexpr int kBlend = 10;  // B_blend

struct Tag {
  int utterance, s_star, clip, mask;
};

struct Scenario {
  std::string name;
  int W = 196, H = 30, C = motion::kFeatures;
  bool with_token = true;
  std::vector<int> utterance_frames;            // L per utterance
  std::vector<int> window_utterance, window_k;  // per batch entry
  std::vector<int> clip_frames;
  std::vector<std::vector<int>> mask_joints;
  std::vector<Tag> tags;  // in the order they were given
  float lambda = 0.65f;   // λ_inj, the request's
  int B() const { return int(window_k.size()); }
  int window_start(int b) const { return window_k[b] * (W - H); }
  RowLayout layout() const { return with_token ? RowLayout::with_token(W) : RowLayout::plain(W); }
};

std::vector<float> clip_data(int clip, int frames) {
  return random_floats(std::size_t(frames) * kRot, 200 + clip, -2, 2);
}
std::vector<std::uint8_t> mask_values(const std::vector<int>& joints) {
  std::vector<std::uint8_t> m(kJ, 0);
  for (int j : joints) m[j] = 1;
  return m;
}

JmiPlan build_plan(const Scenario& s) {
  JmiPlanBuilder builder(s.B(), s.W, s.lambda);
  for (int c = 0; c < int(s.clip_frames.size()); ++c)
    builder.add_clip(clip_data(c, s.clip_frames[c]), s.clip_frames[c], kBlend);
  for (const auto& m : s.mask_joints) builder.add_mask(mask_values(m));
  for (int b = 0; b < s.B(); ++b)
    for (const Tag& t : s.tags)
      if (t.utterance == s.window_utterance[b])
        builder.add_tag(b, s.window_start(b), s.utterance_frames[t.utterance], t.s_star,
                        t.s_star + s.clip_frames[t.clip], t.clip, t.mask);
  return builder.build();
}

// Applies the rules to x0 in place; marks every edited element in `edited`; counts the clip
// floats read. The sequential definition: per window, tags by s* (stable), frame by frame.
void jmi_reference(const Scenario& s, std::vector<float>& x0, std::vector<char>& edited,
                   double& clip_reads) {
  const RowLayout l = s.layout();
  for (int b = 0; b < s.B(); ++b) {
    std::vector<Tag> tags;
    for (const Tag& t : s.tags)
      if (t.utterance == s.window_utterance[b]) tags.push_back(t);
    std::stable_sort(tags.begin(), tags.end(),
                     [](const Tag& a, const Tag& c) { return a.s_star < c.s_star; });
    const int T = s.window_start(b), L = s.utterance_frames[s.window_utterance[b]];
    for (const Tag& t : tags) {
      const int N = s.clip_frames[t.clip];
      const auto g = clip_data(t.clip, N);
      const auto m = mask_values(s.mask_joints[t.mask]);
      for (int f = 0; f < s.W; ++f) {
        const int gf = T + f;  // global frame
        if (gf < t.s_star || gf >= t.s_star + N || gf >= L) continue;
        const int i = gf - t.s_star;
        const float tau =
            float(std::clamp(double(std::min(i + 1, N - i)) / (kBlend + 1), 0.0, 1.0));
        const float phi = s.lambda * tau;
        for (int c = 0; c < kRot; ++c) {
          if (m[c / 6] == 0) continue;
          const std::size_t k = (std::size_t(b) * l.rows_per_window + l.row_offset + f) * s.C + c;
          x0[k] = (1.0f - phi) * x0[k] + phi * g[std::size_t(i) * kRot + c];
          edited[k] = 1;
          clip_reads += 1;
        }
      }
    }
  }
}

OpCase make_case(const Scenario& s) {
  const RowLayout l = s.layout();
  const std::size_t total = std::size_t(l.rows(s.B())) * s.C;
  // Minimal traffic: each edited element read and written once, each clip value used read once.
  double clip_reads = 0;
  std::vector<float> probe(total, 0.0f);
  std::vector<char> edited(total, 0);
  jmi_reference(s, probe, edited, clip_reads);
  const double edited_count = double(std::count(edited.begin(), edited.end(), 1));
  const double bytes = (2.0 * edited_count + clip_reads) * sizeof(float);
  const JmiPlan plan = build_plan(s);
  const std::string shape =
      s.name + " B=" + std::to_string(s.B()) + " segments=" + std::to_string(plan.segment_count());
  return prepared_case(
      "jmi_blend", shape, {{"B", s.B()}, {"W", s.W}, {"segments", plan.segment_count()}}, bytes, 0,
      [=](cl::Context& ctx) {
        auto x0 = random_floats(total, 211, -3, 3);
        auto bufs = upload_all(ctx, {&x0});
        auto dplan = std::make_shared<JmiDevicePlan>(upload_jmi_plan(ctx, plan));
        PreparedCase p;
        p.run = [&ctx, bufs, dplan, l, C = s.C] { jmi_blend(ctx, *dplan, (*bufs)[0], l, C); };
        p.check = [=, &ctx] {
          const auto got = ctx.download<float>((*bufs)[0], total);
          std::vector<float> ref = x0;
          std::vector<char> mark(total, 0);
          double reads = 0;
          jmi_reference(s, ref, mark, reads);
          std::vector<float> g, r;
          for (std::size_t k = 0; k < total; ++k) {
            if (mark[k]) {
              g.push_back(got[k]);
              r.push_back(ref[k]);
            } else if (std::memcmp(&got[k], &x0[k], sizeof(float)) != 0) {
              return OpCheck{INFINITY, 1e-6, "an element outside the edits changed"};
            }
          }
          if (g.empty()) return OpCheck{INFINITY, 1e-6, "the case edits nothing"};
          return relative_check(g, r, 1e-6);
        };
        return p;
      });
}

// Utterance 0 (450 frames) in windows 0–2, utterance 1 (100 frames) in window 0, utterance 2
// in window 0 with no tag; batch order mixed. Tag 1 at s* = 150 crosses window 1's start
// (166); tag 2 overlaps it on shared joints; tag 3 ties tag 1's s* and comes later, so it
// applies after; tag 4 starts before its utterance; tag 5 runs past its utterance's end. They
// are given out of s* order.
Scenario edge_scenario(bool with_token) {
  Scenario s;
  s.name = with_token ? "edges x0-token-rows" : "edges plain";
  s.with_token = with_token;
  s.utterance_frames = {450, 100, 196};
  s.window_utterance = {1, 0, 2, 0, 0};
  s.window_k = {0, 2, 0, 0, 1};
  s.clip_frames = {40, 30, 20, 31};
  s.mask_joints = {{16, 18, 20, 13}, {13, 16, 18, 20, 22, 9}, {0, 1, 2, 3, 16, 54}};
  s.tags = {{0, 170, 1, 1}, {0, 150, 0, 0}, {0, 150, 3, 2}, {1, -5, 2, 0}, {0, 440, 1, 1}};
  s.lambda = 0.8f;  // not the default: a λ lost on the way to the kernel shows
  return s;
}

// `windows` windows per utterance (Double-Take starts), a tag every 90 frames with a
// 45-frame clip, masks alternating between the right arm + hand (19 joints) and the left.
Scenario dense_scenario(int utterances, int windows) {
  Scenario s;
  s.name = "dense";
  const int L = s.W + (windows - 1) * (s.W - s.H);
  std::vector<int> right = {14, 17, 19, 21}, left = {13, 16, 18, 20};
  for (int j = 40; j < 55; ++j) right.push_back(j);
  for (int j = 25; j < 40; ++j) left.push_back(j);
  s.mask_joints = {right, left};
  s.clip_frames = {45, 45};
  for (int u = 0; u < utterances; ++u) {
    s.utterance_frames.push_back(L);
    for (int k = 0; k < windows; ++k) {
      s.window_utterance.push_back(u);
      s.window_k.push_back(k);
    }
    for (int t = 0, start = 20; start < L; ++t, start += 90)
      s.tags.push_back({u, start, t % 2, t % 2});
  }
  return s;
}

}  // namespace

std::vector<OpCase> jmi_cases() {
  return {make_case(edge_scenario(true)), make_case(edge_scenario(false)),
          make_case(dense_scenario(1, 8)), make_case(dense_scenario(8, 8)),
          make_case(dense_scenario(32, 8))};  // DRAM-sized: 256 windows, 68 MB
}

}  // namespace sigcl::ops
