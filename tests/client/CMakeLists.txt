# lcplan (client) tests: unit tests of its pieces, and the binary against loopback servers.
lcplan_test(client_unit_test SOURCES client_unit_test.cc DEPS lcplan_client TIMEOUT 60)
lcplan_test(client_e2e_test SOURCES client_e2e_test.cc
            DEPS lcplan_loopback_server lcplan_client TIMEOUT 120)
add_dependencies(client_e2e_test lcplan)
