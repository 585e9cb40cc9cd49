#!/usr/bin/env bash
# make embedded (issue 19): the firmware (apps/embedded) cross-built for a Cortex-M4F (float)
# and a Cortex-M7 (double) at -Os and -O2, run under QEMU on the MPS2 boards, its heave
# compared with the host build of the same firmware, and the footprint table printed.
#
# Instructions are counted with QEMU's -icount (shift 6: each instruction is 64 ns of virtual
# time, read off the CMSDK timer at 25 MHz: 1.6 ticks an instruction). They are
# instructions, not cycles: a Cortex-M4 takes 1 to 3 cycles for most, 14 for a float divide.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
bin=${BUILD_DIR:-build}/bin
out=${EMBEDDED_DIR:-build-embedded}
seconds=${EMBEDDED_SECONDS:-3600}
start=$SECONDS
scripts/install-deps.sh embedded
mkdir -p "$out"
out=$(cd "$out" && pwd)

# The sea: realistic-mems (JONSWAP Hs 4 m, Tp 10 s, a good MEMS IMU), an hour at 100 Hz.
for real in float double; do
  "$bin/heavekit_record" write --scenario realistic-mems --duration "$seconds" --real $real \
    --out "$out/record_$real.bin" --truth "$out/truth.bin" > "$out/record_$real.txt"
done
cat "$out/record_float.txt"

warnings=(-Wall -Wextra -Werror -Wdouble-promotion)
cxx_flags=(-std=c++17 -fno-exceptions -fno-rtti -fno-threadsafe-statics -ffunction-sections -fdata-sections)
c_flags=(-std=c99 -ffunction-sections -fdata-sections)
includes=(-I"$root/src/runtime/include" -I"$root/src/runtime/c" -I"$root/apps/embedded" -I"$root/tables"
          -I"$root/tables/controller")

# name cpu real opt fft higher_order flash_bytes ram_bytes observer. The observer's images
# carry the observer family beside pole-zero (observer_pass.cpp): on the M4F a 256 kB part,
# the two together being past 128 kB, and a 64 kB stack for its designs' matrices.
builds=(
  "m4f-pz-Os      m4 float  -Os 2048 no  524288  131072 no"
  "m4f-pz-O2      m4 float  -O2 2048 no  524288  131072 no"
  "m4f-pz-O2-1024 m4 float  -O2 1024 no  524288  131072 no"
  "m4f-pz-O2-512  m4 float  -O2 512  no  524288  131072 no"
  "m4f-ho-O2      m4 float  -O2 2048 yes 524288  131072 no"
  "m4f-obs-O2     m4 float  -O2 2048 no  524288  393216 yes"
  "m7-ho-Os       m7 double -Os 2048 yes 2097152 524288 no"
  "m7-ho-O2       m7 double -O2 2048 yes 2097152 524288 yes"
)
if [ -n "${EMBEDDED_ONLY:-}" ]; then  # a developer's run of some images: a regex on their names
  kept=()
  for b in "${builds[@]}"; do [[ ${b%% *} =~ $EMBEDDED_ONLY ]] && kept+=("$b"); done
  builds=("${kept[@]}")
fi

# An image's four objects in the current folder, for the target or the host: the same
# sources, defines and warnings; only the compilers, the board layer and the flags differ.
objects() {  # cc cxx board flags... (uses the caller's defs)
  local cc=$1 cxx=$2 board=$3
  shift 3
  $cc "$@" "${c_flags[@]}" "${warnings[@]}" "${defs[@]}" "${includes[@]}" -c "$root/apps/embedded/firmware.c" -o firmware.o
  $cc "$@" "${c_flags[@]}" "${warnings[@]}" "${defs[@]}" "${includes[@]}" -c "$root/apps/embedded/$board" -o board.o
  $cxx "$@" "${cxx_flags[@]}" "${warnings[@]}" "${defs[@]}" "${includes[@]}" -c "$root/apps/embedded/cascade.cpp" -o cascade.o
  $cxx "$@" "${cxx_flags[@]}" "${warnings[@]}" "${defs[@]}" "${includes[@]}" -c "$root/src/runtime/c/heavekit_runtime.cpp" \
    -o heavekit_runtime.o
  if [ "$obs" = yes ]; then
    $cxx "$@" "${cxx_flags[@]}" "${warnings[@]}" "${defs[@]}" "${includes[@]}" -c "$root/apps/embedded/observer_pass.cpp" -o observer_pass.o
  else
    rm -f observer_pass.o
  fi
}

build_one() {  # name cpu real opt fft ho flash ram obs
  local name=$1 cpu=$2 real=$3 opt=$4 fft=$5 ho=$6 flash=$7 ram=$8 obs=$9 dir="$out/$1"
  mkdir -p "$dir/target" "$dir/host"
  local defs=(-DHEAVEKIT_C_FFT_SIZE=$fft -DHEAVEKIT_C_DELAY_SAMPLES=128) stack=(-Wl,--defsym=STACK_BYTES=24576)
  if [ "$obs" = yes ]; then defs+=(-DFIRMWARE_OBSERVER); stack=(-Wl,--defsym=STACK_BYTES=65536); fi
  if [ "$real" = double ]; then
    defs+=(-DHEAVEKIT_C_DOUBLE -DHEAVEKIT_TABLE_HEADER='"heave_tables_m7.hpp"')
  else
    defs+=(-DHEAVEKIT_TABLE_HEADER='"heave_tables_m4f.hpp"')
  fi
  [ "$ho" = yes ] && defs+=(-DHEAVEKIT_HIGHER_ORDER_HEADER='"heave_higher_order_imu.hpp"')
  local arch
  case $cpu in
    m4) arch=(-mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16) ;;
    m7) arch=(-mcpu=cortex-m7 -mthumb -mfloat-abi=hard -mfpu=fpv5-d16) ;;
  esac
  local cc=arm-none-eabi-gcc cxx=arm-none-eabi-g++
  (
    cd "$dir/target"
    objects $cc $cxx board_qemu.c "${arch[@]}" $opt
    $cxx "${arch[@]}" $opt -nostartfiles --specs=nano.specs --specs=nosys.specs -Wl,--gc-sections -Wl,--no-warn-rwx-segments \
      -T "$root/apps/embedded/cortex_m.ld" -Wl,--defsym=FLASH_BYTES=$flash -Wl,--defsym=RAM_BYTES=$ram "${stack[@]}" \
      -Wl,-Map=firmware.map firmware.o board.o cascade.o heavekit_runtime.o $(ls observer_pass.o 2>/dev/null) -lm -o firmware.elf
  )
  (
    cd "$dir/host"
    objects gcc g++ board_host.c -O2
    g++ firmware.o board.o cascade.o heavekit_runtime.o $(ls observer_pass.o 2>/dev/null) -o firmware -lm
  )
}

run_one() {  # name cpu real obs
  local name=$1 cpu=$2 real=$3 obs=$4 dir="$out/$1" machine
  case $cpu in m4) machine=mps2-an386 ;; m7) machine=mps2-an500 ;; esac
  ln -sf "$out/record_$real.bin" "$dir/target/record.bin"
  ln -sf "$out/record_$real.bin" "$dir/host/record.bin"
  (cd "$dir/host" && ./firmware > run.txt)
  (cd "$dir/target" && timeout 1200 qemu-system-arm -M $machine -nographic -monitor none -serial null \
      -semihosting-config enable=on,target=native -icount shift=6,align=off,sleep=off \
      -kernel firmware.elf > run.txt 2>&1) || { cat "$dir/target/run.txt"; echo "embedded: $name failed under QEMU"; return 1; }
  grep -q "firmware: done" "$dir/target/run.txt" || { cat "$dir/target/run.txt"; echo "embedded: $name did not finish"; return 1; }
  # The stack is painted and its high-water mark read back: one that reached the end overflowed.
  local linked=24576 used
  [ "$obs" = yes ] && linked=65536
  used=$(sed -n 's/.*stack_bytes=\([0-9]*\).*/\1/p' "$dir/target/run.txt" | sort -n | tail -1)
  [ "${used:-0}" -lt "$linked" ] || { echo "embedded: $name used its whole stack ($used of $linked bytes): it overflowed"; return 1; }
}

field() { sed -n "s/.*pass=$2 \(.* \)\?$3=\([0-9]*\).*/\2/p" "$1"; }

# One image per core at a time: -icount makes the counts independent of the host's load.
pids=()
for b in "${builds[@]}"; do
  read -r name cpu real opt fft ho flash ram obs <<< "$b"
  while [ "$(jobs -rp | wc -l)" -ge "$(nproc)" ]; do sleep 0.2; done
  (
    t0=$SECONDS
    build_one $name $cpu $real $opt $fft $ho $flash $ram $obs
    run_one $name $cpu $real $obs
    echo "embedded: $name built and run in $((SECONDS - t0)) s"
  ) > "$out/$name.log" 2>&1 &
  pids+=("$!")
done
for i in "${!builds[@]}"; do
  read -r name _ <<< "${builds[$i]}"
  if ! wait "${pids[$i]}"; then cat "$out/$name.log"; echo "embedded: $name FAILED"; exit 1; fi
  cat "$out/$name.log"
done

# Instructions from ticks, by each image's own calibration loop (board_qemu.c).
report="$out/footprint.txt"
{
  printf '%-15s %6s %6s %6s %6s | %6s %6s %8s %7s %10s | %6s %7s %10s | %8s\n' build flash ram data+bss stack \
    casc rt rt_worst adapt adapt_worst casc_ho adapt_ho adapt_worst_ho max_diff
  printf '%-15s %6s %6s %6s %6s | %-41s | %-26s | %8s\n' "" kB kB kB kB \
    "pole-zero: instructions per sample" "higher order: instr./sample" m
} > "$report"
for b in "${builds[@]}"; do
  read -r name cpu real opt fft ho flash ram obs <<< "$b"
  dir="$out/$name"
  run="$dir/target/run.txt"
  read -r text data bss < <(arm-none-eabi-size -A "$dir/target/firmware.elf" | awk '
    /^\.text|^\.rodata|^\.ARM\.exidx/ {t += $2} /^\.data/ {d += $2} /^\.bss/ {b += $2} END {print t, d, b}')
  cal=$(sed -n 's/.*ticks_per_2M_instructions=\([0-9]*\).*/\1/p' "$run")
  stack=$(sed -n 's/.*stack_bytes=\([0-9]*\).*/\1/p' "$run" | sort -n | tail -1)
  per() {  # ticks, samples: instructions per sample
    awk -v t="$1" -v n="$2" -v c="$cal" 'BEGIN { if (t == "" || n == "" || n == 0) print "-"; else printf "%.0f", t * 2e6 / c / n }'
  }
  mean() { per "$(field "$run" "$1" ticks_total)" "$(field "$run" "$1" samples)"; }
  worst() { per "$(field "$run" "$1" ticks_worst)" "$(field "$run" "$1" samples | sed 's/.*/1/')"; }
  diff=0
  for fam in pole_zero higher_order observer; do
    [ -f "$dir/target/heave_$fam.bin" ] || continue
    "$bin/heavekit_record" compare --real $real --record "$out/record_$real.bin" --truth "$out/truth.bin" "$dir/target/heave_$fam.bin" \
      "$dir/host/heave_$fam.bin" > "$dir/compare_$fam.txt"
    diff=$(awk -v a="$diff" -v d="$(cat "$dir/compare_$fam.txt")" 'BEGIN {
      n = split(d, kv, /[ =]/); m = a; for (i = 1; i < n; i += 2) if (kv[i] ~ /diff/ && kv[i + 1] + 0 > m) m = kv[i + 1] + 0; print m }')
  done
  printf '%-15s %6.1f %6.1f %6.1f %6.1f | %6s %6s %8s %7s %10s | %6s %7s %10s | %8.2g\n' "$name" \
    "$(awk -v x=$((text + data)) 'BEGIN{print x/1024}')" "$(awk -v x=$((data + bss + stack)) 'BEGIN{print x/1024}')" \
    "$(awk -v x=$((data + bss)) 'BEGIN{print x/1024}')" "$(awk -v x=$stack 'BEGIN{print x/1024}')" \
    "$(mean cascade_pole_zero)" "$(mean realtime_pole_zero)" "$(worst realtime_pole_zero)" \
    "$(mean adaptive_pole_zero)" "$(worst adaptive_pole_zero)" \
    "$(mean cascade_higher_order)" "$(mean adaptive_higher_order)" "$(worst adaptive_higher_order)" "$diff" >> "$report"
done
# The observer's images: its own line each, beside its image's bare pole-zero cascade.
{
  printf '\n%-15s | %8s %10s %7s | %7s %11s %11s | %8s %7s\n' observer obs obs_worst "x casc" designs design_mean design_worst all "x casc"
  printf '%-15s | %-27s | %-31s | %-16s\n' "" "sample: instructions" "re-designs, between samples" "amortized, both"
} >> "$report"
for b in "${builds[@]}"; do
  read -r name cpu real opt fft ho flash ram obs <<< "$b"
  [ "$obs" = yes ] || continue
  run="$out/$name/target/run.txt"
  cal=$(sed -n 's/.*ticks_per_2M_instructions=\([0-9]*\).*/\1/p' "$run")
  instr() { awk -v t="$1" -v n="$2" -v c="$cal" 'BEGIN { if (t == "" || n == "" || n == 0) print "-"; else printf "%.0f", t * 2e6 / c / n }'; }
  o_mean=$(instr "$(field "$run" observer ticks_total)" "$(field "$run" observer samples)")
  o_worst=$(instr "$(field "$run" observer ticks_worst)" 1)
  casc=$(instr "$(field "$run" cascade_pole_zero ticks_total)" "$(field "$run" cascade_pole_zero samples)")
  designs=$(field "$run" observer designs)
  ratio() { awk -v a="$1" -v b="$2" 'BEGIN { if (b > 0 && a != "-") printf "%.1f", a / b; else print "-" }'; }
  step_ticks=$(field "$run" observer ticks_total) design_ticks=$(field "$run" observer design_ticks_total)
  all=$(instr "$(( ${step_ticks:-0} + ${design_ticks:-0} ))" "$(field "$run" observer samples)")
  printf '%-15s | %8s %10s %7s | %7s %11s %11s | %8s %7s\n' "$name" "$o_mean" "$o_worst" "$(ratio "$o_mean" "$casc")" "${designs:--}" \
    "$(instr "$(field "$run" observer design_ticks_total)" "$designs")" "$(instr "$(field "$run" observer design_ticks_worst)" 1)" \
    "$all" "$(ratio "$all" "$casc")" >> "$report"
done
cat "$report"
cat <<'NOTE'

flash: .text + .rodata + .data's image; ram: .data + .bss + the stack's high-water mark (painted).
casc: the bare cascade at one design; rt: the adaptive filter without the delayed output; adapt:
with it (D = 30 s); each amortized over the record (its FFTs and re-designs included); *_worst:
the most expensive single sample. Instructions per sample under QEMU -icount, not cycles.
max_diff: the largest heave difference from the host build of the same firmware (real-time and
delayed outputs, every family) [m]. observer: the observer family with its fixed-lag smoother at
D = 5 s (observer_pass.cpp), its re-designs in the background: obs, the sample's own work
(what an interrupt runs), amortized and at worst; design_*: the re-designs (spectrum fits and
Riccati solve, in software double on the M4F), run between samples as a main loop would; all:
both, amortized; x casc: over the same image's bare pole-zero cascade.
Per build and family:
NOTE
for f in "$out"/*/compare_*.txt; do echo "  $(basename "$(dirname "$f")") $(basename "$f" .txt | sed 's/compare_//'): $(cat "$f")"; done
echo "embedded: done in $((SECONDS - start)) s"
