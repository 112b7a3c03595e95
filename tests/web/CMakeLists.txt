# `lcplan web` in a real browser (issue 28): Debian's chromium, headless, driven by playwright-core
# (tests/web/package-lock.json, installed by deploy/install-deps.sh with npm ci). Registered when
# chromium and node are installed (install-deps installs both for `make test`); `make
# test-browser` runs it alone. Screenshots: <build>/web-screenshots/.
find_program(LCPLAN_CHROMIUM NAMES chromium chromium-browser)
find_program(LCPLAN_NODE NAMES node nodejs)
if(LCPLAN_CHROMIUM AND LCPLAN_NODE AND TARGET lcplan-server)
  add_test(NAME web_browser_test
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/browser_test.sh $<TARGET_FILE_DIR:lcplan>
                   ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/maps
                   ${PROJECT_BINARY_DIR}/web-screenshots)
  set_tests_properties(web_browser_test PROPERTIES TIMEOUT 300 LABELS "web;browser")
else()
  message(STATUS "lcplan: no chromium or node: web_browser_test is not registered "
                 "(deploy/install-deps.sh installs them)")
endif()
