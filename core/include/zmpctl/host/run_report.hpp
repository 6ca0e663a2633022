#pragma once
/// @file The report of a run: summary.json (result, phases, final state, backend as built,
/// plugins, faults, loop timing) and the one-line explanation of an early stop.
#include <string>

#include <nlohmann/json.hpp>

#include "zmpctl/backend.hpp"

namespace zmpctl {

class Runner;

/// The model as the backend built it (total mass, CoM, links, contact points), as written
/// to summary.json's backend.model; `compare` checks that every backend built the same one.
nlohmann::json backend_model_json(const BackendInfo& info);

/// summary.json of @p runner (after or during a run).
nlohmann::json run_summary(const Runner& runner);

/// Why the run stopped early ("" if it ran to the end): a blow-up naming the signal, a
/// backend fault with the engine's message, a fall naming the criterion, or a signal.
std::string stop_message(const Runner& runner);

}  // namespace zmpctl
