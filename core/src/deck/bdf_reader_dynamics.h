#pragma once
// Bulk data cards of transient response (private to the reader): CGAP, PGAP, TIC, DAREA, DLOAD,
// TLOAD1, TLOAD2, TABLED1, TSTEPNL, TSTEP (dynamic_cards.h). Formats: MSC Nastran Quick Reference.
#include <map>
#include <string>

#include "deck/bdf_reader_shells_solids.h"

namespace flexrom::core {

// Adds the handlers of the cards above, reading into `m`.
void add_dynamics_handlers(Model& m, std::map<std::string, CardHandler>& handlers);

// Cross references of the cards above (properties, grids, coordinate systems, tables, load sets);
// run after the coordinate systems are resolved. Throws InputError naming the card.
void check_dynamics_references(const Model& m);

}  // namespace flexrom::core
