#pragma once
// AgentParams (the TeamAgent's parameters, team_agent.hpp) from YAML and written out as YAML: the
// file tacit-sim reads with --agent-params FILE and tacitd with the config key `agent_params`
// (docs/simulator.md, docs/tacitd.md). `tacit-sim agent-params --defaults` writes the defaults.
//
// The file holds a subset of AgentParams, every key optional (an absent key keeps the base
// struct's value):
//   top level  the mode-tacit scalars of AgentParams: area_of_interest, min_site_confidence,
//              striker_min_interval, records_pose_drift, records_ball_drift, max_record_age,
//              repair_after, repair_stagger, urgent_repair, commit_delay,
//              commit_delay_per_loss, assumed_loss,
//              striker_commit_delay, striker_commit_delay_per_loss,
//              striker_commit_delay_per_loss_squared, striker_out_delay
//   striker:   StrikerParams (AgentParams::striker, who plays the ball in mode tacit)
//   tasks:     TaskParams (AgentParams::coordination.tasks, the role targets)
//   context:   ContextParams (AgentParams::coordination.context, attack / defend / ball lost)
// Every value is a finite number. Strict: an unknown key or group, a duplicate key, a value that
// is not a number, a group that is not a mapping, or a value the structs' validate() functions
// refuse is an AgentParamsError.
#include <stdexcept>
#include <string>

#include "tacit/core/team_agent.hpp"

namespace tacit {

/// A file that cannot be used. what() = "agent params <source>: <key>: <reason>", where <key> is
/// the dotted path of the offending key ("striker.stay_bonus", "commit_delay"); "<params>" when
/// no key applies (YAML syntax, a document that is not a mapping, a file that cannot be read).
/// <reason> ends with " (line L, column C)" (1-based) when a position in the document applies.
class AgentParamsError : public std::runtime_error {
 public:
  AgentParamsError(const std::string& source, const std::string& key, const std::string& reason);
  const std::string& key() const { return key_; }

 private:
  std::string key_;
};

/// Parses the YAML document `text` over `base`: the keys the document gives replace `base`'s
/// values, the others keep them. An empty document returns `base`. `source_name` names the text
/// in messages (a file path).
/// Precondition: `base` is valid (AgentParams::validate() accepts it); an invalid base may be
/// reported against a key the document does not give.
/// Throws AgentParamsError for: a YAML syntax error; a document that is not a mapping; a key that
/// is not a string; an unknown top-level key or group (the message lists the known ones); an
/// unknown key inside a group; a duplicate key; a group that is not a mapping; a value that is
/// not a finite number; a value that StrikerParams::validate(), validate(TaskParams, field of
/// base.coordination), validate(ContextParams) or AgentParams::validate() refuses (their
/// std::invalid_argument becomes an AgentParamsError naming the key the document set).
AgentParams agent_params_from_yaml(const std::string& text, const std::string& source_name,
                                   const AgentParams& base = {});

/// Reads the file at `path` and parses it over the defaults (agent_params_from_yaml with
/// source_name = path). Throws AgentParamsError for a file that cannot be opened or read, and for
/// everything agent_params_from_yaml throws for.
AgentParams load_agent_params_file(const std::string& path);

/// Every supported field of `params` as a YAML document, grouped as above with a one-line comment
/// per group, numbers in their shortest exact form: agent_params_from_yaml() of it gives back the
/// same values. Never fails (non-finite values are written as .nan / .inf, which the reader
/// refuses).
std::string agent_params_yaml(const AgentParams& params);

}  // namespace tacit
