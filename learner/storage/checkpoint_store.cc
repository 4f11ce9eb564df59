#include "learner/storage/checkpoint_store.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/strip.h"
#include "common/status.h"
#include "google/protobuf/text_format.h"
#include "learner/storage/durable_file.h"
#include "spdlog/spdlog.h"

namespace mpdqn::learner {
namespace {

namespace fs = std::filesystem;

constexpr uint32_t kFormat = 1;
constexpr absl::string_view kHeader = "# mpdqn checkpoint metadata crc32 ";
constexpr size_t kMaxMetadataBytes = 64u << 20;

// checkpoint-<n>.pt → n; false for any other name.
bool UpdatesOf(const fs::path& p, int64_t* updates) {
  const std::string file = p.filename().string();
  absl::string_view name = file;
  return absl::ConsumePrefix(&name, "checkpoint-") && absl::ConsumeSuffix(&name, ".pt") &&
         absl::SimpleAtoi(name, updates) && *updates >= 0;
}

struct Entry {
  fs::path path;
  int64_t updates;
  fs::file_time_type written;
};

// Newest first.
std::vector<Entry> ListEntries(const std::string& dir) {
  std::vector<Entry> all;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    int64_t updates;
    if (!entry.is_regular_file(ec) || !UpdatesOf(entry.path(), &updates)) continue;
    all.push_back({entry.path(), updates, fs::last_write_time(entry.path(), ec)});
  }
  std::sort(all.begin(), all.end(), [](const Entry& a, const Entry& b) {
    return a.written != b.written ? a.written > b.written : a.updates > b.updates;
  });
  return all;
}

absl::StatusOr<v1::CheckpointMetadata> ReadChecked(const Entry& e, CheckpointChecks checks) {
  const std::string meta_path = e.path.string() + ".meta";
  std::error_code ec;
  const uintmax_t meta_size = fs::file_size(meta_path, ec);
  if (ec) {
    return absl::DataLossError(absl::StrCat("checkpoint ", e.path.string(),
                                            " has no metadata file ", meta_path));
  }
  if (meta_size > kMaxMetadataBytes) {
    return absl::DataLossError(absl::StrCat(meta_path, ": ", meta_size, " bytes"));
  }
  std::ifstream in(meta_path, std::ios::binary);
  std::stringstream bytes;
  bytes << in.rdbuf();
  if (!in) return absl::InternalError(absl::StrCat("reading ", meta_path));
  MPDQN_ASSIGN_OR_RETURN(v1::CheckpointMetadata meta,
                   CheckpointStore::DecodeMetadata(bytes.str(), meta_path));
  if (meta.updates() != e.updates) {
    return absl::DataLossError(absl::StrCat(meta_path, " is for ", meta.updates(),
                                            " updates, the file name says ", e.updates));
  }
  if (checks == CheckpointChecks::kMetadata) return meta;
  uint64_t size = 0;
  uint32_t crc = 0;
  MPDQN_RETURN_IF_ERROR(FileChecksum(e.path.string(), &size, &crc));
  if (size != meta.weights_bytes() || crc != meta.weights_crc32()) {
    return absl::DataLossError(absl::StrFormat(
        "checkpoint %s is damaged: %d bytes with CRC-32 %08x, its metadata says %d bytes with "
        "%08x",
        e.path.string(), size, crc, meta.weights_bytes(), meta.weights_crc32()));
  }
  return meta;
}

}  // namespace

std::string CheckpointStore::EncodeMetadata(const v1::CheckpointMetadata& metadata) {
  std::string text;
  google::protobuf::TextFormat::PrintToString(metadata, &text);
  return absl::StrCat(kHeader, absl::StrFormat("%08x", Crc32(text.data(), text.size())), "\n",
                      text);
}

absl::StatusOr<v1::CheckpointMetadata> CheckpointStore::DecodeMetadata(const std::string& bytes,
                                                                       const std::string& path) {
  absl::string_view rest = bytes;
  const size_t eol = rest.find('\n');
  uint32_t want = 0;
  if (!absl::ConsumePrefix(&rest, kHeader) || eol == absl::string_view::npos ||
      eol != kHeader.size() + 8 ||
      !absl::SimpleHexAtoi(rest.substr(0, 8), &want)) {
    return absl::DataLossError(absl::StrCat(path, ": not checkpoint metadata (no '", kHeader,
                                            "<crc32>' line)"));
  }
  rest.remove_prefix(9);
  if (Crc32(rest.data(), rest.size()) != want) {
    return absl::DataLossError(absl::StrCat(path, ": checksum does not match (damaged)"));
  }
  v1::CheckpointMetadata meta;
  google::protobuf::TextFormat::Parser parser;
  parser.AllowPartialMessage(false);
  if (!parser.ParseFromString(std::string(rest), &meta)) {
    return absl::DataLossError(absl::StrCat(path, ": does not parse as CheckpointMetadata"));
  }
  if (meta.format() != kFormat) {
    return absl::DataLossError(absl::StrCat(path, ": metadata format ", meta.format(),
                                            ", this learner reads ", kFormat));
  }
  return meta;
}

absl::StatusOr<std::string> CheckpointStore::Write(
    int64_t updates, const std::function<absl::Status(const std::string&)>& save,
    v1::CheckpointMetadata metadata) {
  if (dir_.empty()) return absl::FailedPreconditionError("no checkpoint directory configured");
  std::error_code ec;
  fs::create_directories(dir_, ec);
  if (ec) return absl::InternalError(absl::StrCat("creating '", dir_, "': ", ec.message()));
  const std::string path = absl::StrCat(dir_, "/checkpoint-", updates, ".pt");
  const std::string tmp = path + ".tmp", meta = path + ".meta";
  MPDQN_RETURN_IF_ERROR(save(tmp));
  MPDQN_RETURN_IF_ERROR(SyncFile(tmp));
  uint64_t size = 0;
  uint32_t crc = 0;
  MPDQN_RETURN_IF_ERROR(FileChecksum(tmp, &size, &crc));
  metadata.set_format(kFormat);
  metadata.set_updates(updates);
  metadata.set_weights_bytes(size);
  metadata.set_weights_crc32(crc);
  MPDQN_RETURN_IF_ERROR(WriteFileSynced(meta + ".tmp", EncodeMetadata(metadata)));
  fs::rename(meta + ".tmp", meta, ec);
  if (!ec) fs::rename(tmp, path, ec);
  if (ec) return absl::InternalError(absl::StrCat("renaming checkpoint: ", ec.message()));
  MPDQN_RETURN_IF_ERROR(SyncDir(dir_));
  const std::vector<Entry> all = ListEntries(dir_);
  for (size_t i = static_cast<size_t>(std::max(keep_, 1)); i < all.size(); ++i) {
    fs::remove(all[i].path, ec);
    fs::remove(all[i].path.string() + ".meta", ec);
  }
  if (all.size() > static_cast<size_t>(std::max(keep_, 1))) MPDQN_RETURN_IF_ERROR(SyncDir(dir_));
  return path;
}

std::vector<StoredCheckpoint> CheckpointStore::List(CheckpointChecks checks) const {
  std::vector<StoredCheckpoint> out;
  for (const Entry& e : ListEntries(dir_)) {
    StoredCheckpoint c;
    c.path = e.path.string();
    c.updates = e.updates;
    c.metadata = ReadChecked(e, checks);
    out.push_back(std::move(c));
  }
  return out;
}

absl::StatusOr<StoredCheckpoint> CheckpointStore::Newest() const {
  std::vector<StoredCheckpoint> all = List(CheckpointChecks::kMetadata);
  if (all.empty()) return absl::NotFoundError(absl::StrCat("no checkpoint in '", dir_, "'"));
  return std::move(all.front());
}

}  // namespace mpdqn::learner
