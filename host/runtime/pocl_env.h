#pragma once

namespace sigcl::cl {

// PoCL aborts the process when its kernel cache folder cannot be written. Before the first
// OpenCL call: if POCL_CACHE_DIR is unset and PoCL's default folder ($XDG_CACHE_HOME/pocl or
// $HOME/.cache/pocl) is not writable, point POCL_CACHE_DIR at a private folder under $TMPDIR.
// Idempotent; a user's POCL_CACHE_DIR is never changed.
void ensure_pocl_cache_dir();

}  // namespace sigcl::cl
