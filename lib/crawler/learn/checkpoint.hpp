// Checkpoint files: the binary container learners save their full state in.
//
// Layout (little-endian): magic "CRWLCKPT" (8 bytes), format version (u32), payload size (u64),
// payload, FNV-1a 64 checksum of the payload (u64). The payload is core::BinaryWriter's
// format (exact doubles and engine states), so a restored learner continues bit for bit.
// Writes are atomic: the file is written to PATH.tmp, flushed and renamed over PATH, so a crash
// leaves either the old or the new checkpoint, never half of one.
#pragma once

#include <cstdint>
#include <string>

#include "crawler/core/binary_io.hpp"

namespace crawler::learn {

// A checkpoint that cannot be read: what() is one line naming the file and the problem.
using CheckpointError = core::CorruptDataError;
using core::BinaryReader;
using core::BinaryWriter;

// 2: GaConfig::estimator; 3: episode and fault counts (Learner and Record); 4: the method's own
// settings (learn/settings.hpp) instead of every method's configuration; 5: GA-IS experience
// archive and ESS guard (settings, state, Record::experience and guard_excluded); 6: the episode
// seeds of a generation drawn before it runs, each episode's actions on its own stream
// (learn/rollout.hpp): the stored engine states mean something else, so an older run would
// resume differently from how it began, and is refused; 7: a record's diagnostics as the
// method's named columns (their count, then one f64 each, the shared ones first:
// learn/method.hpp) after its fault counts, instead of five fixed fields; 8: the experience
// archive's likelihoods from the batch kernel (is/batch_likelihood.hpp) instead of the
// reference, so a version-7 archive run would resume with values of the other kernel; 9: the
// periodic class's archive likelihoods from the batch kernel too (it had the reference); 10:
// falls counted (the fall rule, env/episode.hpp): the learner's fell episodes after its faulted
// ones, each record's fell_episodes and eval_fell after eval_faulted, and an episode's flags
// word with bit 1 for a fall (bit 0 the fault it held before). A version-9 file reads as one
// with no falls counted so far (they count from the resume on), and continues bit for bit: the
// fall rule zeroed the same episodes then. Except for a robot that stands on a touch sensor:
// since 10 its touch bits at reset are its contacts (they read 0 before, env/crawler_env.cpp),
// so such a run resumes in the corrected env, not as it began. 11: the GA's box (GaSettings::
// bound, after undx_beta); a version-10 file reads with the box off, as it ran, and continues
// bit for bit. 12: GA-IS's survivors rule (GaIsSettings::survivors, after ess_target); a
// version-11 file reads with "replace", as it ran, and continues bit for bit. 13: GA-IS's
// recommendation (GaIsSettings::recommend_ess, after survivors); a version-12 file reads with 0,
// as it ran, and continues bit for bit.
constexpr std::uint32_t kCheckpointVersion = 13;
// The oldest version read. 8 differs from 9 only for GA-IS over an experience archive in the
// periodic class, which Learner::load refuses in a version-8 file (learn/learner.cpp): every
// other run of version 8 continues bit for bit.
constexpr std::uint32_t kOldestCheckpointVersion = 8;

// Wraps the payload (magic, version, size, checksum) and writes it atomically.
void writeCheckpointFile(const std::string& path, const std::string& payload);
// Reads and verifies a checkpoint; returns its payload, and its format version in `version`
// when given. Throws CheckpointError.
std::string readCheckpointFile(const std::string& path, std::uint32_t* version = nullptr);

}  // namespace crawler::learn
