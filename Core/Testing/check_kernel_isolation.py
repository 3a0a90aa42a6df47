"""No code that a CPU without AVX may run uses AVX: in Core's library every function with VEX or
EVEX instructions (mnemonics v...) lies in the namespace of the AVX2 or AVX-512 kernel, is one of
their entry points (traceFrameAvx2/Avx512, called only where the CPU has the set), or is called
only from such code (an inline function of the standard library or GLM that only a kernel
object emitted). A violation is a function built for AVX that baseline code calls: the copy
kept at link time was a kernel object's (kernels/KernelIsa.h, the link order in Core/CMakeLists.txt).

    python3 check_kernel_isolation.py <libIsoKDCore.so>
"""
import re
import subprocess
import sys

KERNEL = re.compile(r"::(avx2|avx512)::")
ENTRY_POINTS = ("isokd::detail::traceFrameAvx2(", "isokd::detail::traceFrameAvx512(")
HEADER = re.compile(r"^([0-9a-f]+) <(.+)>:$")
INSTRUCTION = re.compile(r"^\s+[0-9a-f]+:\t(\S+)\s*(.*)$")
TARGET = re.compile(r"^([0-9a-f]+) <(.+?)(\+0x[0-9a-f]+)?>$")

listing = subprocess.run(["objdump", "-d", "-C", "--no-show-raw-insn", sys.argv[1]], check=True,
                         capture_output=True, text=True).stdout
# By address (local clones of one name, e.g. .isra copies, exist once per object): name, whether
# it uses VEX, the addresses it calls or jumps to. A PLT entry stands for the function it names.
functions, names, plt = {}, {}, {}
address = None
for line in listing.splitlines():
    header = HEADER.match(line)
    if header:
        address = int(header.group(1), 16)
        functions[address] = [header.group(2), False, set()]
        if header.group(2).endswith("@plt"):
            plt[address] = header.group(2).removesuffix("@plt")
        else:
            names.setdefault(header.group(2), address)
        continue
    instruction = INSTRUCTION.match(line)
    if not instruction or address is None:
        continue
    mnemonic, operands = instruction.groups()
    if mnemonic.startswith("v"):
        functions[address][1] = True
    target = TARGET.match(operands) if mnemonic.startswith(("call", "jmp")) else None
    if target and target.group(3) is None and int(target.group(1), 16) != address:
        functions[address][2].add(int(target.group(1), 16))
# Calls through the PLT reach the exported function of that name.
for entry in functions.values():
    entry[2] = {names.get(plt[t], t) if t in plt else t for t in entry[2]}


def allowed(function):
    return bool(KERNEL.search(function)) or function.startswith(ENTRY_POINTS)


avx = {a for a, (f, vex, _) in functions.items() if vex and not allowed(f)}
callers = {}
for caller, (_, _, called) in functions.items():
    for target in called:
        callers.setdefault(target, set()).add(caller)
violations = []
for a in sorted(avx, key=lambda a: functions[a][0]):
    baseline = sorted(functions[c][0] for c in callers.get(a, ()) if not functions[c][1] and not allowed(functions[c][0]))
    if baseline:
        violations.append(f"{functions[a][0]}\n    built for AVX, called by baseline code: {baseline[0]}")
kernel_functions = sum(1 for f, _, _ in functions.values() if KERNEL.search(f))
print(f"{len(functions)} functions, {kernel_functions} in the AVX2 and AVX-512 kernels' namespaces, "
      f"{len(avx)} others with AVX instructions (called only from AVX code)")
if kernel_functions == 0:
    violations.append("no function of the AVX2 or AVX-512 kernel found: is the library built for x86-64?")
if violations:
    sys.exit("\n".join(violations[:20]))
