#pragma once
// Policy weights on disk: a torch archive with the format tag, the architecture (JSON) and the
// module's parameters and buffers. Written atomically (temp file + rename).
#include <filesystem>
#include <optional>

#include "AttentionModel.h"

namespace gantryplan::policy {

inline constexpr const char* kPolicyFormat = "gantryplan.policy.v1";

void saveModel(AttentionModel& model, const std::filesystem::path& path);
// An archive written as one file with writeFileAtomically (its folder created, nothing but a
// regular file ever replaced, IoError naming the path when the file system refuses).
void writeArchive(torch::serialize::OutputArchive& archive, const std::filesystem::path& path);
// Throws InputError naming the file when it is missing, corrupt, of another format, or (with
// `expected`) of another architecture.
AttentionModel loadModel(const std::filesystem::path& path, const std::optional<PolicyConfig>& expected = std::nullopt);
// The same from the file's bytes; `file` names them in messages.
AttentionModel modelFromBytes(const std::string& bytes, const std::string& file,
                              const std::optional<PolicyConfig>& expected = std::nullopt);

// The start of a fine-tuning run: the weights in `path` in a model of architecture `target`. The
// stored architecture must equal `target` except that it may lack the detour bias; the added
// parameters then keep their initial values (zero encoder scales: the stored model's encoder).
AttentionModel loadModelForFineTuning(const std::filesystem::path& path, const PolicyConfig& target);

// Module parameters to/from an archive (checkpoints reuse this).
void writeModule(AttentionModel& model, torch::serialize::OutputArchive& archive);
AttentionModel readModule(torch::serialize::InputArchive& archive, const std::string& file,
                          const std::optional<PolicyConfig>& expected);

}  // namespace gantryplan::policy
