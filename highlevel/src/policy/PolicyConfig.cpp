#include "highlevel/policy/PolicyConfig.h"

#include <nlohmann/json.hpp>
#include <stdexcept>
#include "core/Error.h"

namespace gantryplan {

std::string PolicyConfig::toJson() const {
    return nlohmann::json{{"embedding_dim", embeddingDim},     {"heads", heads},
                          {"encoder_layers", encoderLayers},   {"feed_forward_dim", feedForwardDim},
                          {"tanh_clip", tanhClip},             {"matrix_bias", matrixBias},
                          {"detour_bias", detourBias},         {"candidates", candidates},
                          {"model", "kool-attention-sdvrp-v1"}}
        .dump();
}

PolicyConfig PolicyConfig::fromJson(const std::string& text) {
    try {
        const auto j = nlohmann::json::parse(text);
        if (j.at("model") != "kool-attention-sdvrp-v1") throw InputError("unknown model type");
        PolicyConfig c;
        c.embeddingDim = j.at("embedding_dim");
        c.heads = j.at("heads");
        c.encoderLayers = j.at("encoder_layers");
        c.feedForwardDim = j.at("feed_forward_dim");
        c.tanhClip = j.at("tanh_clip");
        c.matrixBias = j.at("matrix_bias");
        c.detourBias = j.value("detour_bias", false);
        c.candidates = j.value("candidates", 0);
        if (c.embeddingDim <= 0 || c.heads <= 0 || c.embeddingDim % c.heads != 0 || c.encoderLayers < 0 ||
            c.feedForwardDim <= 0 || c.candidates < 0)
            throw InputError("inconsistent dimensions");
        return c;
    } catch (const nlohmann::json::exception& e) {
        throw InputError(std::string("policy configuration: ") + e.what());
    }
}

}  // namespace gantryplan
