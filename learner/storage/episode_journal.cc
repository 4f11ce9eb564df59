#include "learner/storage/episode_journal.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <vector>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/strip.h"
#include "common/status.h"
#include "learner/storage/durable_file.h"
#include "spdlog/spdlog.h"

namespace mpdqn::learner {
namespace {

namespace fs = std::filesystem;

void PutU32(uint32_t v, char* out) {
  for (int i = 0; i < 4; ++i) out[i] = static_cast<char>((v >> (8 * i)) & 0xff);
}
uint32_t GetU32(const char* in) {
  uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v |= static_cast<uint32_t>(static_cast<unsigned char>(in[i])) << (8 * i);
  return v;
}

std::string SegmentName(uint64_t first_index) {
  return absl::StrFormat("journal-%020d.log", first_index);
}

// journal-<n>.log → n.
bool FirstIndexOf(const fs::path& p, uint64_t* index) {
  const std::string file = p.filename().string();
  absl::string_view name = file;
  return absl::ConsumePrefix(&name, "journal-") && absl::ConsumeSuffix(&name, ".log") &&
         absl::SimpleAtoi(name, index);
}

struct Segment {
  fs::path path;
  uint64_t first_index;
};

std::vector<Segment> ListSegments(const std::string& dir) {
  std::vector<Segment> all;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    uint64_t first;
    if (entry.is_regular_file(ec) && FirstIndexOf(entry.path(), &first)) {
      all.push_back({entry.path(), first});
    }
  }
  std::sort(all.begin(), all.end(),
            [](const Segment& a, const Segment& b) { return a.first_index < b.first_index; });
  return all;
}

std::string ErrnoText() { return std::strerror(errno); }

struct ScanResult {
  uint64_t next_index = 0;
  fs::path last_file;      // empty: no file
  uint64_t last_size = 0;  // bytes of whole records in it
};

// Whether `bytes` (what follows a bad record's header in a file) hold a whole record that
// checks: then the bad record is not the last one written, and dropping it would drop records
// after it. Bounded: past `budget` checksummed bytes it answers true (refuse rather than guess).
bool HoldsAWholeRecord(const std::string& bytes) {
  uint64_t budget = 64ull << 20;
  for (size_t p = 0; p + 8 <= bytes.size(); ++p) {
    const uint32_t length = GetU32(bytes.data() + p);
    if (length == 0 || length > bytes.size() - p - 8) continue;  // appends are never empty
    if (length > budget) return true;
    budget -= length;
    if (Crc32(bytes.data() + p + 8, length) == GetU32(bytes.data() + p + 4)) return true;
  }
  return false;
}

// Reads every record in order through `visit`. A torn tail is what a crash in the middle of an
// append leaves, never an acknowledged record: the last thing in the last file, either cut
// short by the end of the file (a header of under 8 bytes, or a payload shorter than its
// length, with no whole record in what is there and not itself a whole record under a damaged
// length), or zeros from its header to the end (a machine crash before the data blocks were
// written). It is cut off the file with `repair`, only skipped without. Anything else that
// does not check — a checksum mismatch even in the last record, a length over the limit — is
// DataLoss naming the file and offset (etcd's rule for its write-ahead log).
absl::StatusOr<ScanResult> Scan(const std::string& dir, const EpisodeJournal::Visitor& visit,
                                bool repair) {
  ScanResult result;
  const std::vector<Segment> segments = ListSegments(dir);
  v1::SubmitEpisodesRequest request;
  std::error_code ec;
  for (size_t s = 0; s < segments.size(); ++s) {
    const Segment& segment = segments[s];
    const bool last = s + 1 == segments.size();
    if (s > 0 && segment.first_index != result.next_index) {
      return absl::DataLossError(absl::StrCat("journal file ", segment.path.string(),
                                              " starts at record ", segment.first_index,
                                              " but the one before ends at ",
                                              result.next_index));
    }
    result.next_index = segment.first_index;
    std::ifstream in(segment.path, std::ios::binary);
    if (!in) return absl::InternalError(absl::StrCat("reading ", segment.path.string()));
    const uint64_t file_size = fs::file_size(segment.path, ec);
    if (ec) return absl::InternalError(absl::StrCat("reading ", segment.path.string()));
    uint64_t offset = 0;
    std::string payload;
    while (true) {
      char header[8];
      in.read(header, 8);
      const std::streamsize got = in.gcount();
      if (got == 0) break;  // a clean end
      std::string problem;
      bool torn = false;  // the bad record is the last thing in the file
      uint32_t length = 0;
      if (got < 8) {
        problem = "a cut-short record header";
        torn = true;
      } else {
        length = GetU32(header);
        if (length > EpisodeJournal::kMaxRecordBytes) {
          problem = absl::StrCat("a record length of ", length, " bytes");
        } else if (length == 0) {  // appends are never empty
          problem = "an empty record";
          payload.resize(file_size - offset - 8);
          in.read(payload.data(), static_cast<std::streamsize>(payload.size()));
          torn = GetU32(header + 4) == 0 &&
                 std::all_of(payload.begin(), payload.end(), [](char c) { return c == 0; });
        } else {
          const uint64_t rest = file_size - offset - 8;
          payload.resize(std::min<uint64_t>(length, rest));
          in.read(payload.data(), static_cast<std::streamsize>(payload.size()));
          if (length > rest) {
            problem = "a cut-short record";
            torn = Crc32(payload.data(), payload.size()) != GetU32(header + 4) &&
                   !HoldsAWholeRecord(payload);
          } else if (Crc32(payload.data(), length) != GetU32(header + 4)) {
            problem = "a record whose checksum does not match";
          } else if (!request.ParseFromString(payload)) {
            problem = "a record that does not parse";
          }
        }
      }
      if (!problem.empty()) {
        if (!last || !torn) {
          return absl::DataLossError(absl::StrCat(
              "journal file ", segment.path.string(), " has ", problem, " at byte ", offset,
              last ? " with more after it" : " (not the last file)",
              ": acknowledged records may be damaged; move the journal aside to resume "
              "without it"));
        }
        if (repair) {
          spdlog::warn("journal {}: {} at byte {}: dropping the torn tail (an append the crash "
                       "interrupted, never acknowledged)",
                       segment.path.string(), problem, offset);
          in.close();
          fs::resize_file(segment.path, offset, ec);
          if (ec) return absl::InternalError(absl::StrCat("truncating ", segment.path.string()));
          MPDQN_RETURN_IF_ERROR(SyncFile(segment.path.string()));
        }
        break;
      }
      if (visit) MPDQN_RETURN_IF_ERROR(visit(result.next_index, request));
      ++result.next_index;
      offset += 8 + length;
    }
    if (last) {
      result.last_file = segment.path;
      result.last_size = offset;
    }
  }
  return result;
}

}  // namespace

absl::Status EpisodeJournal::Read(const std::string& dir, const Visitor& visit) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return absl::NotFoundError(absl::StrCat("no journal at '", dir, "'"));
  return Scan(dir, visit, /*repair=*/false).status();
}

absl::StatusOr<std::unique_ptr<EpisodeJournal>> EpisodeJournal::Open(const std::string& dir,
                                                                      bool fsync,
                                                                      const Visitor& visit,
                                                                      uint64_t segment_bytes) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) return absl::InternalError(absl::StrCat("creating '", dir, "': ", ec.message()));
  std::unique_ptr<EpisodeJournal> journal(new EpisodeJournal(dir, fsync, segment_bytes));
  MPDQN_ASSIGN_OR_RETURN(ScanResult scan, Scan(dir, visit, /*repair=*/true));
  journal->next_index_ = scan.next_index;
  if (scan.last_file.empty()) {
    MPDQN_RETURN_IF_ERROR(journal->StartSegment());
  } else {
    journal->fd_ = ::open(scan.last_file.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
    if (journal->fd_ < 0) {
      return absl::InternalError(absl::StrCat("opening ", scan.last_file.string(), ": ", ErrnoText()));
    }
    journal->segment_size_ = scan.last_size;
    journal->segment_path_ = scan.last_file.string();
  }
  return journal;
}

EpisodeJournal::~EpisodeJournal() {
  if (fd_ >= 0) ::close(fd_);
}

absl::Status EpisodeJournal::StartSegment() {
  // The new file is made and its name synced before the old one is let go: on failure appends
  // stay on the old file and the next one tries again (truncating what this try left).
  const std::string path = absl::StrCat(dir_, "/", SegmentName(next_index_));
  const int fd = ::open(path.c_str(), O_WRONLY | O_APPEND | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) return absl::UnavailableError(absl::StrCat("creating ", path, ": ", ErrnoText()));
  if (absl::Status s = SyncDir(dir_); !s.ok()) {
    ::close(fd);
    return absl::UnavailableError(s.message());
  }
  if (fd_ >= 0) ::close(fd_);
  fd_ = fd;
  segment_size_ = 0;
  segment_path_ = path;
  return absl::OkStatus();
}

absl::Status EpisodeJournal::Recover() {
  // A failed append may have left part or all of its record behind the last acknowledged one
  // (and after a failed fdatasync the kernel may have dropped the dirty pages): cut the file
  // back to the acknowledged records and sync that before anything is appended behind them.
  struct stat st;
  if (::ftruncate(fd_, static_cast<off_t>(segment_size_)) != 0 || ::fdatasync(fd_) != 0 ||
      ::fstat(fd_, &st) != 0 || static_cast<uint64_t>(st.st_size) != segment_size_) {
    return absl::UnavailableError(absl::StrCat(
        "the episode journal file ", segment_path_, " failed earlier and cannot be repaired yet (",
        ErrnoText(), "): requests are refused until it can"));
  }
  spdlog::warn("journal {}: repaired after a failed append; accepting requests again", dir_);
  broken_ = false;
  return absl::OkStatus();
}

absl::Status EpisodeJournal::Append(const v1::SubmitEpisodesRequest& request) {
  if (broken_) MPDQN_RETURN_IF_ERROR(Recover());
  if (segment_size_ >= segment_bytes_) MPDQN_RETURN_IF_ERROR(StartSegment());
  const size_t length = request.ByteSizeLong();
  if (length == 0) return absl::InvalidArgumentError("an empty journal record");
  if (length > kMaxRecordBytes) {
    return absl::InvalidArgumentError(absl::StrCat("a journal record of ", length, " bytes"));
  }
  std::string record(8 + length, '\0');
  if (!request.SerializeToArray(record.data() + 8, static_cast<int>(length))) {
    return absl::InternalError("serializing a journal record");
  }
  PutU32(static_cast<uint32_t>(length), record.data());
  PutU32(Crc32(record.data() + 8, length), record.data() + 4);
  size_t written = 0;
  while (written < record.size()) {
    const ssize_t n = ::write(fd_, record.data() + written, record.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      // Nothing more is appended until Recover has cut the partial record off again.
      broken_ = true;
      return absl::UnavailableError(absl::StrCat("writing the episode journal file ",
                                                 segment_path_, ": ",
                                                 n < 0 ? ErrnoText() : "no progress"));
    }
    written += static_cast<size_t>(n);
  }
  if (fsync_ && ::fdatasync(fd_) != 0) {
    broken_ = true;
    return absl::UnavailableError(
        absl::StrCat("syncing the episode journal file ", segment_path_, ": ", ErrnoText()));
  }
  segment_size_ += record.size();
  ++next_index_;
  return absl::OkStatus();
}

void EpisodeJournal::DropBefore(uint64_t index) {
  const std::vector<Segment> segments = ListSegments(dir_);
  std::error_code ec;
  // A file's records end where the next file begins; the last file is the one being written.
  bool removed = false;
  for (size_t s = 0; s + 1 < segments.size(); ++s) {
    if (segments[s + 1].first_index <= index) removed |= fs::remove(segments[s].path, ec);
  }
  if (removed) {
    if (absl::Status s = SyncDir(dir_); !s.ok()) spdlog::warn("journal: {}", s.ToString());
  }
}

}  // namespace mpdqn::learner
