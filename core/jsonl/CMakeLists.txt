# The JSON-line printer of every --json output (nlohmann-json; no other module).
lcplan_library(lcplan_jsonl SOURCES json_line.cc DEPS nlohmann_json::nlohmann_json)
