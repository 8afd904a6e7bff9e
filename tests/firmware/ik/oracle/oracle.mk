# oracle.mk: the IK QP against cvxopt (host only: needs Debian's python3-cvxopt).
HOST_ONLY_TESTS += test_firmware_ik_oracle
