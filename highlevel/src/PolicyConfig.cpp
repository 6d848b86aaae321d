#include "gantryplan/highlevel/policy/PolicyConfig.h"

#include <nlohmann/json.hpp>
#include <stdexcept>

#include "gantryplan/core/Error.h"
#include "gantryplan/core/JsonView.h"
#include "gantryplan/highlevel/Instance.h"

namespace gantryplan {

std::string PolicyConfig::toJson() const {
    return nlohmann::json{{"embedding_dim", embeddingDim},      {"heads", heads},           {"encoder_layers", encoderLayers},
                          {"feed_forward_dim", feedForwardDim}, {"tanh_clip", tanhClip},    {"matrix_bias", matrixBias},
                          {"detour_bias", detourBias},          {"candidates", candidates}, {"model", "kool-attention-sdvrp-v1"}}
        .dump();
}

void PolicyConfig::validate() const {
    auto require = [](bool ok, const std::string& what) {
        if (!ok) throw InputError("policy architecture: " + what);
    };
    require(embeddingDim >= 1 && embeddingDim <= 1024, "embedding_dim must be 1..1024, got " + std::to_string(embeddingDim));
    require(heads >= 1 && heads <= 64, "heads must be 1..64, got " + std::to_string(heads));
    require(embeddingDim % heads == 0,
            "embedding_dim " + std::to_string(embeddingDim) + " must be a multiple of heads " + std::to_string(heads));
    require(encoderLayers >= 0 && encoderLayers <= 16, "encoder_layers must be 0..16, got " + std::to_string(encoderLayers));
    require(feedForwardDim >= 1 && feedForwardDim <= 8192,
            "feed_forward_dim must be 1..8192, got " + std::to_string(feedForwardDim));
    require(tanhClip > 0 && tanhClip <= 1000, "tanh_clip must be in (0, 1000]");
    require(candidates >= 0 && candidates <= InstanceBounds::maxTasks,
            "candidates must be 0.." + std::to_string(InstanceBounds::maxTasks) + ", got " + std::to_string(candidates));
}

PolicyConfig PolicyConfig::fromJson(const std::string& text, const std::string& file) {
    const nlohmann::json document = parseJsonText(text, file);
    const JsonView j(document, file);
    if (j.string("model") != "kool-attention-sdvrp-v1")
        j.at("model").fail("is '" + j.string("model") + "', expected 'kool-attention-sdvrp-v1'");
    auto count = [&](const std::string& key, long long fallback, bool required) {
        if (!required && !j.has(key)) return static_cast<int>(fallback);
        const long long v = j.integer(key);
        if (v < -1000000 || v > 1000000) j.at(key).fail("is out of range");
        return static_cast<int>(v);
    };
    PolicyConfig c;
    c.embeddingDim = count("embedding_dim", 0, true);
    c.heads = count("heads", 0, true);
    c.encoderLayers = count("encoder_layers", 0, true);
    c.feedForwardDim = count("feed_forward_dim", 0, true);
    c.tanhClip = j.number("tanh_clip");
    c.matrixBias = j.at("matrix_bias").boolean();
    c.detourBias = j.has("detour_bias") ? j.at("detour_bias").boolean() : false;
    c.candidates = count("candidates", 0, false);
    try {
        c.validate();
    } catch (const InputError& e) {
        throw InputError(file + ": " + e.what());
    }
    return c;
}

}  // namespace gantryplan
