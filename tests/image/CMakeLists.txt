lcplan_test(image_test SOURCES image_test.cc DEPS lcplan_image PNG::PNG)
