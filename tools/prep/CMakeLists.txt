find_package(OpenSSL REQUIRED)
lcplan_executable(lcplan-prep
  SOURCES main.cc render.cc
  DEPS lcplan_bundle lcplan_mapfile lcplan_image CLI11::CLI11 absl::str_format OpenSSL::Crypto
       lcplan_jsonl)
