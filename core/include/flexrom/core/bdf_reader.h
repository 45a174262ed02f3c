#pragma once
// Nastran bulk data -> core::Model. Every card that changes what flexrom computes is read or
// rejected with an error naming it; cards without effect on the results (output requests,
// PLOTEL, ...) are counted in Model::ignored_cards and reported in one warning line.
#include <string>

#include "flexrom/core/model.h"

namespace flexrom::core {

struct ReadOptions {
  DeckReadOptions deck;
};

Model read_model(const std::string& path, const ReadOptions& options = {});
Model read_model_text(const std::string& text, const std::string& name,
                      const ReadOptions& options = {});
// Builds a model from an already lexed deck (cross-references checked, systems resolved).
Model build_model(const Deck& deck);

// "ignored 3 cards without effect on the analysis: PLOTEL (2), DTI (1)" or "".
std::string ignored_cards_summary(const Model& model);

}  // namespace flexrom::core
