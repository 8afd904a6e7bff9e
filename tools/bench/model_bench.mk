# model_bench.mk: the dynamics benchmark (bench_model) against MuJoCo, for the ROBOT= robot.
BENCH_LIBS_model += -lmujoco -lurdfdom_model
$(BUILD)/obj/tools/bench/model_bench.o: EXTRA_CXXFLAGS += -DMODEL_BENCH_URDF='"$(abspath $(ROBOT))"'
$(BUILD)/obj/tools/bench/model_bench.o: $(ROBOT_CHOICE)
