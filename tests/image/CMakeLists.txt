lcplan_test(image_test SOURCES image_test.cc DEPS lcplan_image PkgConfig::CAIRO)
