#include "host/io/npz.h"

#include <zip.h>

#include <algorithm>

#include "host/common/error.h"
#include "host/io/atomic_file.h"
#include "host/io/input_file.h"

namespace sigcl::io {
namespace {

constexpr std::string_view kSuffix = ".npy";
constexpr time_t kFixedMtime = 315532800;  // 1980-01-01, zip's epoch: byte-identical outputs

std::string zip_error_text(zip_error_t* e) {
  const std::string s = zip_error_strerror(e);
  zip_error_fini(e);
  return s;
}

}  // namespace

struct NpzReader::Impl {
  std::string bytes;  // libzip reads from here; it must outlive `archive`
  std::string origin;
  zip_t* archive = nullptr;
  std::vector<std::string> names;
  std::map<std::string, zip_uint64_t> index;
  ~Impl() {
    if (archive) zip_discard(archive);
  }
};

NpzReader NpzReader::from_bytes(std::string bytes, const std::string& origin) {
  auto impl = std::make_shared<Impl>();
  impl->bytes = std::move(bytes);
  impl->origin = origin;
  if (impl->bytes.empty()) fail_input(origin, "empty file, expected a .npz archive");
  zip_error_t err;
  zip_error_init(&err);
  zip_source_t* src = zip_source_buffer_create(impl->bytes.data(), impl->bytes.size(), 0, &err);
  if (!src) fail_input(origin, "cannot read archive: " + zip_error_text(&err));
  impl->archive = zip_open_from_source(src, ZIP_RDONLY | ZIP_CHECKCONS, &err);
  if (!impl->archive) {
    zip_source_free(src);
    fail_input(origin, "not a valid .npz (zip) archive: " + zip_error_text(&err));
  }
  zip_error_fini(&err);
  const zip_int64_t n = zip_get_num_entries(impl->archive, 0);
  if (n < 0 || static_cast<std::uint64_t>(n) > kMaxNpzMembers)
    fail_input(origin, std::to_string(n) + " members, more than the limit of " +
                           std::to_string(kMaxNpzMembers));
  for (zip_uint64_t i = 0; i < static_cast<zip_uint64_t>(n); ++i) {
    const char* raw = zip_get_name(impl->archive, i, ZIP_FL_ENC_GUESS);
    if (!raw) continue;
    std::string name = raw;
    if (!name.empty() && name.back() == '/') continue;  // a folder entry
    if (name.size() > kSuffix.size() &&
        name.compare(name.size() - kSuffix.size(), kSuffix.size(), kSuffix) == 0)
      name.resize(name.size() - kSuffix.size());
    if (impl->index.emplace(name, i).second) impl->names.push_back(name);
  }
  NpzReader r;
  r.impl_ = std::move(impl);
  return r;
}

NpzReader NpzReader::open(const std::string& path) {
  return from_bytes(read_input_file(path), path);
}

const std::string& NpzReader::origin() const { return impl_->origin; }
const std::vector<std::string>& NpzReader::names() const { return impl_->names; }
bool NpzReader::has(const std::string& name) const { return impl_->index.count(name) != 0; }

NpyArray NpzReader::get(const std::string& name) const {
  const std::string where = impl_->origin + ": " + name;
  const auto it = impl_->index.find(name);
  if (it == impl_->index.end()) {
    std::string have;
    for (const auto& n : impl_->names) have += (have.empty() ? "" : ", ") + n;
    fail_input(impl_->origin, "missing array \"" + name + "\" (the archive holds: " +
                                  (have.empty() ? "nothing" : have) + ")");
  }
  zip_stat_t st;
  zip_stat_init(&st);
  if (zip_stat_index(impl_->archive, it->second, 0, &st) != 0 || !(st.valid & ZIP_STAT_SIZE))
    fail_input(where, "cannot read the member's size from the archive");
  // The declared size decides the allocation, so it is checked before anything is inflated.
  if (st.size > kMaxNpzMemberBytes)
    fail_input(where, "member declares " + std::to_string(st.size) +
                          " bytes, more than the limit of " + std::to_string(kMaxNpzMemberBytes));
  if ((st.valid & ZIP_STAT_COMP_SIZE) && st.size > (st.comp_size + 1) * kMaxDeflateRatio)
    fail_input(where, "member declares " + std::to_string(st.size) + " bytes from " +
                          std::to_string(st.comp_size) +
                          " compressed bytes, more than deflate can produce");
  zip_file_t* f = zip_fopen_index(impl_->archive, it->second, 0);
  if (!f) fail_input(where, std::string("cannot open member: ") + zip_strerror(impl_->archive));
  std::string data(static_cast<std::size_t>(st.size) + 1, '\0');  // one spare byte detects overruns
  std::uint64_t got = 0;
  while (got < data.size()) {
    const zip_int64_t k = zip_fread(f, data.data() + got, data.size() - got);
    if (k < 0) {
      const std::string why = zip_file_strerror(f);
      zip_fclose(f);
      fail_input(where, "corrupt member: " + why);
    }
    if (k == 0) break;
    got += static_cast<std::uint64_t>(k);
  }
  zip_fclose(f);
  if (got > st.size)
    fail_input(where, "member is larger than its declared " + std::to_string(st.size) + " bytes");
  if (got < st.size)
    fail_input(where, "member is truncated: " + std::to_string(got) + " of " +
                          std::to_string(st.size) + " bytes");
  data.resize(static_cast<std::size_t>(st.size));
  return parse_npy(data, where);
}

void NpzWriter::add(const std::string& name, NpyArray array) {
  for (auto& m : members_)
    if (m.first == name) {
      m.second = std::move(array);
      return;
    }
  members_.emplace_back(name, std::move(array));
}

std::string NpzWriter::to_bytes(bool compress) const {
  zip_error_t err;
  zip_error_init(&err);
  zip_source_t* out = zip_source_buffer_create(nullptr, 0, 0, &err);
  if (!out) throw RuntimeError("npz: " + zip_error_text(&err));
  zip_source_keep(out);  // survives zip_close, which is when the archive is written into it
  zip_t* za = zip_open_from_source(out, ZIP_TRUNCATE, &err);
  if (!za) {
    zip_source_free(out);
    throw RuntimeError("npz: " + zip_error_text(&err));
  }
  std::vector<std::string> payloads;  // libzip reads them at zip_close
  payloads.reserve(members_.size());
  auto abort_with = [&](const std::string& why) {
    zip_discard(za);
    zip_source_free(out);
    throw RuntimeError("npz: " + why);
  };
  for (const auto& [name, array] : members_) {
    payloads.push_back(serialize_npy(array));
    zip_source_t* s = zip_source_buffer(za, payloads.back().data(), payloads.back().size(), 0);
    if (!s) abort_with(zip_strerror(za));
    const zip_int64_t idx =
        zip_file_add(za, (name + ".npy").c_str(), s, ZIP_FL_ENC_UTF_8 | ZIP_FL_OVERWRITE);
    if (idx < 0) {
      zip_source_free(s);
      abort_with(zip_strerror(za));
    }
    const auto i = static_cast<zip_uint64_t>(idx);
    if (zip_set_file_compression(za, i, compress ? ZIP_CM_DEFLATE : ZIP_CM_STORE, 0) != 0 ||
        zip_file_set_mtime(za, i, kFixedMtime, 0) != 0)
      abort_with(zip_strerror(za));
  }
  if (zip_close(za) != 0) abort_with(zip_strerror(za));

  std::string bytes;
  zip_stat_t st;
  zip_stat_init(&st);
  if (zip_source_stat(out, &st) != 0 || zip_source_open(out) != 0) {
    zip_source_free(out);
    throw RuntimeError("npz: cannot read back the archive");
  }
  bytes.resize(static_cast<std::size_t>(st.size));
  const zip_int64_t n = zip_source_read(out, bytes.data(), bytes.size());
  zip_source_close(out);
  zip_source_free(out);
  if (n < 0 || static_cast<std::uint64_t>(n) != st.size)
    throw RuntimeError("npz: short read of the archive");
  return bytes;
}

void NpzWriter::write(const std::string& path, bool compress) const {
  write_file_atomic(path, to_bytes(compress));
}

}  // namespace sigcl::io
