# The drive benchmark is a script over lcplan and lcplan-server: build/bin/lcplan-bench-drive runs
# it on this build (bench/run.sh picks it up with the other lcplan-bench-* programs).
configure_file(lcplan-bench-drive.in ${PROJECT_BINARY_DIR}/bin/lcplan-bench-drive @ONLY
               USE_SOURCE_PERMISSIONS)
