#pragma once
// Row gathers from a [V, D] table by int32 ids held on the device.
#include "host/runtime/context.h"

namespace sigcl::ops {

// out[out_offset + i·out_ld : … + D] = table[ids[ids_offset + i], :] for i < n. An id outside
// [0, V) gives a zero row (callers validate ids earlier; this only keeps reads in bounds).
// out_ld = 0 means D; a wider out_ld writes into a column slice (e.g. s into c = [a; s]).
// pe[timestep]: ids is the sampler's device list of all K timesteps and ids_offset picks one.
void gather_rows(cl::Context& ctx, const cl::Buffer& table, int V, int D, const cl::Buffer& ids,
                 int ids_offset, int n, const cl::Buffer& out, int out_offset = 0, int out_ld = 0);

// The word embedding: out[i, :] = table[ids[i], :] for the n token ids (text_emb).
void embedding(cl::Context& ctx, const cl::Buffer& table, int V, int D, const cl::Buffer& ids,
               int n, const cl::Buffer& out, int out_offset = 0, int out_ld = 0);

}  // namespace sigcl::ops
