# discipline.mk: the embedded-discipline checks that run in `make test`.
SCRIPT_TESTS_ALL += tests/discipline/forbidden_symbols_selftest.sh tests/discipline/forbidden_symbols_test.sh
SCRIPT_TESTS += tests/discipline/include_direction_test.sh
