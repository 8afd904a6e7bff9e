#!/usr/bin/env bash
# include_direction_test.sh: the include-direction check on the real tree, and a self-test that
# it names each forbidden include planted in a scratch tree.
set -u
pass=0; fail=0
report() { if [[ $1 -eq 0 ]]; then pass=$((pass + 1)); echo "ok   $2"; else fail=$((fail + 1)); echo "FAIL $2"; fi; }

"$PYTHON" tools/checks/check_includes.py .; report $? "real tree has no forbidden includes"

scratch=$BUILD/discipline/include_scratch
rm -rf "$scratch"; mkdir -p "$scratch"/{firmware/core,firmware/app,hal/sim,drivers,sim_host/devices}
printf '#include "drivers/x.h"\n' > "$scratch/firmware/core/a.cc"
printf '#include <ode/ode.h>\n' > "$scratch/firmware/core/b.cc"
printf '#include <sys/socket.h>\n' > "$scratch/firmware/core/c.cc"
printf '#include "hal/socketcan/bus.h"\n' > "$scratch/firmware/core/d.cc"
printf '#include <vector>\n' > "$scratch/drivers/e.cc"
printf '#include "firmware/core/types.h"\n' > "$scratch/hal/f.h"
printf '#include <unistd.h>\n' > "$scratch/hal/g.h"
printf '#include <sys/socket.h>\n#include "drivers/x.h"\n#include <ode/ode.h>\n' > "$scratch/firmware/app/ok.cc"
printf '#include <unistd.h>\n' > "$scratch/hal/sim/ok.cc"
printf '#include <ode/ode.h>\n#include "firmware/core/types.h"\n' > "$scratch/sim_host/ok.cc"
printf '#include <ode/ode.h>\n' > "$scratch/sim_host/devices/h.cc"
printf '#include "sim_host/ode_world.h"\n' > "$scratch/sim_host/devices/i.h"
printf '#include "firmware/controller/controller.h"\n' > "$scratch/sim_host/devices/j.h"
printf '#include "hal/sim/sim_can_network.h"\n' > "$scratch/sim_host/devices/k.h"
printf '#include "sim_host/rng.h"\n#include "sim_host/devices/plant.h"\n#include "firmware/core/types.h"\n#include "drivers/wiring.h"\n#include <vector>\n' > "$scratch/sim_host/devices/ok.cc"
text=$("$PYTHON" tools/checks/check_includes.py "$scratch" 2>&1); rc=$?
[[ $rc -ne 0 ]]; report $? "planted violations make the check fail"
for want in 'firmware/core/a.cc:1: includes "drivers/x.h"' 'firmware/core/b.cc:1: includes <ode/ode.h>' \
            'firmware/core/c.cc:1: includes <sys/socket.h>' 'firmware/core/d.cc:1: includes "hal/socketcan/bus.h"' \
            'drivers/e.cc:1: includes <vector>' 'hal/f.h:1: includes "firmware/core/types.h"' \
            'hal/g.h:1: includes <unistd.h>' 'firmware/app/ok.cc:3: includes <ode/ode.h>' \
            'sim_host/devices/h.cc:1: includes <ode/ode.h>' 'sim_host/devices/i.h:1: includes "sim_host/ode_world.h"' \
            'sim_host/devices/j.h:1: includes "firmware/controller/controller.h"' \
            'sim_host/devices/k.h:1: includes "hal/sim/sim_can_network.h"'; do
  grep -qF -- "$want" <<<"$text"; report $? "names $want"
done
for clean in 'firmware/app/ok.cc:1' 'firmware/app/ok.cc:2' 'hal/sim/ok.cc' 'sim_host/ok.cc' 'sim_host/devices/ok.cc'; do
  ! grep -qF -- "$clean" <<<"$text"; report $? "allows $clean"
done
echo "$pass passed, $fail failed"
[[ $fail -eq 0 ]]
