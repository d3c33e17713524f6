# Scripts only: loop_vs_cyclictest.sh and throughput.sh run the built binaries (see README "Performance").
