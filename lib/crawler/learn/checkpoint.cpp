#include "crawler/learn/checkpoint.hpp"

#include "crawler/core/output_file.hpp"

#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

namespace crawler::learn {

namespace {
using core::getLe;
using core::putLe;
constexpr char kMagic[8] = {'C', 'R', 'W', 'L', 'C', 'K', 'P', 'T'};

}  // namespace

void writeCheckpointFile(const std::string& path, const std::string& payload) {
  std::string out(kMagic, sizeof kMagic);
  putLe(out, kCheckpointVersion, 4);
  putLe(out, payload.size(), 8);
  out += payload;
  putLe(out, core::fnv1a64(payload), 8);
  core::writeFileAtomic(path, out);
}

std::string readCheckpointFile(const std::string& path, std::uint32_t* version_out) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw CheckpointError(path + ": cannot open checkpoint");
  std::ostringstream ss;
  ss << f.rdbuf();
  const std::string all = ss.str();
  const std::size_t header = sizeof kMagic + 4 + 8;
  if (all.size() < header + 8) throw CheckpointError(path + ": truncated checkpoint");
  if (std::memcmp(all.data(), kMagic, sizeof kMagic) != 0)
    throw CheckpointError(path + ": not a crawler checkpoint (bad magic)");
  const std::uint64_t version = getLe(all, sizeof kMagic, 4);
  if (version < kOldestCheckpointVersion)
    throw CheckpointError(path + ": checkpoint format version " + std::to_string(version) +
                          " was written by an older program (this one reads version " +
                          std::to_string(kCheckpointVersion) +
                          "), whose runs this one cannot continue exactly: start the run again");
  if (version > kCheckpointVersion)
    throw CheckpointError(path + ": checkpoint format version " + std::to_string(version) +
                          ", this program reads version " + std::to_string(kCheckpointVersion));
  const std::uint64_t size = getLe(all, sizeof kMagic + 4, 8);
  if (all.size() != header + size + 8)
    throw CheckpointError(path + ": truncated checkpoint (size does not match its header)");
  std::string payload = all.substr(header, std::size_t(size));
  if (getLe(all, header + std::size_t(size), 8) != core::fnv1a64(payload))
    throw CheckpointError(path + ": corrupt checkpoint (checksum mismatch)");
  if (version_out) *version_out = std::uint32_t(version);
  return payload;
}

}  // namespace crawler::learn
