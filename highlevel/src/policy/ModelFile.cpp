#include "ModelFile.h"

#include <sstream>

#include "gantryplan/core/AtomicFile.h"
#include "gantryplan/core/Error.h"

namespace gantryplan::policy {

namespace {
// Every parameter and buffer `to` shares by name with `from`; the others keep their initial values.
void copyWeights(AttentionModel& from, AttentionModel& to) {
    torch::NoGradGuard noGrad;
    const auto parameters = from->named_parameters(), buffers = from->named_buffers();
    for (auto& p : to->named_parameters())
        if (const torch::Tensor* source = parameters.find(p.key())) p.value().copy_(*source);
    for (auto& b : to->named_buffers())
        if (const torch::Tensor* source = buffers.find(b.key())) b.value().copy_(*source);
}
}  // namespace

void writeModule(AttentionModel& model, torch::serialize::OutputArchive& archive) {
    archive.write("format", c10::IValue(std::string(kPolicyFormat)));
    archive.write("config", c10::IValue(model->config().toJson()));
    torch::serialize::OutputArchive weights;
    model->save(weights);
    archive.write("model", weights);
}

AttentionModel readModule(torch::serialize::InputArchive& archive, const std::string& file,
                          const std::optional<PolicyConfig>& expected) {
    c10::IValue format, config;
    if (!archive.try_read("format", format) || !format.isString() || format.toStringRef() != kPolicyFormat)
        throw InputError(file + ": not a gantryplan policy file (format tag missing or not " + kPolicyFormat + ")");
    if (!archive.try_read("config", config) || !config.isString())
        throw InputError(file + ": policy file has no architecture record");
    const PolicyConfig stored = PolicyConfig::fromJson(config.toStringRef(), file + " (architecture record)");
    if (expected && !(*expected == stored))
        throw InputError(file + ": weights are for architecture " + stored.toJson() + ", expected " + expected->toJson());
    AttentionModel model(stored);
    torch::serialize::InputArchive weights;
    if (!archive.try_read("model", weights)) throw InputError(file + ": policy file has no weights");
    try {
        model->load(weights);
    } catch (const c10::Error& e) {
        throw InputError(file + ": weights do not match the architecture: " + e.what_without_backtrace());
    }
    return model;
}

void saveModel(AttentionModel& model, const std::filesystem::path& path) {
    torch::serialize::OutputArchive archive;
    writeModule(model, archive);
    writeArchive(archive, path);
}

void writeArchive(torch::serialize::OutputArchive& archive, const std::filesystem::path& path) {
    std::ostringstream bytes;
    archive.save_to(bytes);
    writeFileAtomically(path, bytes.str());
}

AttentionModel loadModel(const std::filesystem::path& path, const std::optional<PolicyConfig>& expected) {
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) throw InputError(path.string() + ": no such policy file");
    return modelFromBytes(readTextFile(path), path.string(), expected);
}

AttentionModel modelFromBytes(const std::string& bytes, const std::string& file, const std::optional<PolicyConfig>& expected) {
    torch::serialize::InputArchive archive;
    try {
        archive.load_from(bytes.data(), bytes.size());
    } catch (const c10::Error&) {
        throw InputError(file + ": cannot read policy file (corrupt or not a torch archive)");
    }
    return readModule(archive, file, expected);
}

AttentionModel loadModelForFineTuning(const std::filesystem::path& path, const PolicyConfig& target) {
    AttentionModel stored = loadModel(path);
    if (stored->config() == target) return stored;
    PolicyConfig sameWeights = stored->config();
    sameWeights.candidates = target.candidates;
    if (sameWeights == target) {  // only the decoding setting differs: the same weights, retargeted
        AttentionModel model(target);
        copyWeights(stored, model);
        return model;
    }
    PolicyConfig widened = stored->config();
    widened.detourBias = target.detourBias;
    widened.candidates = target.candidates;  // a decoding setting, no weights
    if (!(widened == target) || stored->config().detourBias)
        throw InputError(path.string() + ": weights are for architecture " + stored->config().toJson() +
                         ", cannot start " + target.toJson() + " from them");
    AttentionModel model(target);
    copyWeights(stored, model);
    return model;
}

}  // namespace gantryplan::policy
