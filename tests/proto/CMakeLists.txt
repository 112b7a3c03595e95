lcplan_test(proto_roundtrip_test SOURCES proto_roundtrip_test.cc DEPS lcplan_proto)
lcplan_test(artifact_test SOURCES artifact_test.cc DEPS lcplan_artifact)
