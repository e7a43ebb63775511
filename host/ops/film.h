#pragma once
// Assembly of the transformer input seq [B, N+1, D] (docs/design.md#denoiser, steps 5–8), D =
// d_model = d_motion + d_cond. Both write into seq in place of a concat + add.
#include "host/runtime/context.h"

namespace sigcl::ops {

// Frame rows: for window b, frame n (row r = b·N + n of the [B·N, ·] inputs)
//   seq[b, 1+n, 0:dm]     = h[r] ⊙ (1 + gamma[r]) + beta[r] + pe[1+n, 0:dm]
//   seq[b, 1+n, dm:dm+dc] = c[r] + pe[1+n, dm:dm+dc]
// h [B·N, dm]; gamma_beta [B·N, 2·dm] with gamma the first dm columns (torch chunk(2, -1));
// c [B·N, dc] (dc = d_audio + d_text); pe [≥ N+1, dm+dc], the sin/cos table.
void film_concat(cl::Context& ctx, const cl::Buffer& h, const cl::Buffer& gamma_beta,
                 const cl::Buffer& c, const cl::Buffer& pe, const cl::Buffer& seq, int B, int N,
                 int d_motion, int d_cond);

// Token rows: seq[b, 0, :] = temb[temb_row + b · temb_stride] + gproj[b] + pe[0] for b < B.
// temb holds rows of D: one per window (temb_stride 1), or one shared by every window
// (temb_stride 0; the sampler keeps all K timestep embeddings and picks row temb_row per step);
// gproj [B, D].
void token_row(cl::Context& ctx, const cl::Buffer& temb, int temb_row, int temb_stride,
               const cl::Buffer& gproj, const cl::Buffer& pe, const cl::Buffer& seq, int B, int N,
               int D);

}  // namespace sigcl::ops
