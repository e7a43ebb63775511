#pragma once
// Fixtures the io/motion tests build at test time: files, sound files, SMPL-X clips.
#include <functional>
#include <string>
#include <vector>

#include "tests/support.h"

namespace sigcl::test {

std::string write_text(const std::string& path, const std::string& text);  // returns path
std::string read_bytes(const std::string& path);
bool file_exists(const std::string& path);
// Entries of a folder (names), to check that nothing was left behind.
std::vector<std::string> list_dir(const std::string& dir);

// A sound file through libsndfile: `format` is an SF_FORMAT_* major|subtype; `frames` holds
// frames × channels interleaved samples.
std::string write_sound(const std::string& path, int format, int rate, int channels,
                        const std::vector<float>& frames);

// An SMPL-X clip .npz: poses [T, width] from pose(t, column), mocap_frame_rate = fps under
// `rate_key` (none when empty), trans [T,3] zeros unless `with_trans` is false.
std::string clip_npz(int n_frames, double fps, const std::function<double(int, int)>& pose,
                     int width = 165, const std::string& rate_key = "mocap_frame_rate",
                     bool with_trans = true);

// A one-line error: what the InputError thrown by `f` said ("" when nothing was thrown; a test
// failure when something else was thrown).
std::string input_error_of(const std::function<void()>& f);

// Checks that `f` throws an InputError whose message is one line holding every one of `parts`
// (typically the file name and the field or problem).
void check_input_error(const std::function<void()>& f, const std::vector<std::string>& parts);

// Runs `code` in Debian's /usr/bin/python3 after `import numpy as np` (the reference reader of
// .npy/.npz); stdout and stderr together.
CliResult run_numpy(const std::string& code);

std::string source_path(const std::string& relative);  // a path inside the source tree

}  // namespace sigcl::test
