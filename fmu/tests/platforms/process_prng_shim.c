/*
 * A stand-in bcryptprimitives.dll for the wine-run tests only (never shipped in the FMU).
 * Rust's standard library on Windows 10 and later takes its random seeds from ProcessPrng in
 * bcryptprimitives.dll; real Windows has it, wine 8 does not, so a DLL that imports it fails
 * to load there. Placed beside the test master, this one answers ProcessPrng from
 * RtlGenRandom (advapi32's SystemFunction036), which wine has.
 */
#include <windows.h>

BOOLEAN WINAPI SystemFunction036(PVOID buffer, ULONG length);

__declspec(dllexport) BOOL WINAPI ProcessPrng(PBYTE data, SIZE_T length) {
    while (length > 0) {
        ULONG chunk = length > 0x10000000 ? 0x10000000 : (ULONG)length;
        if (!SystemFunction036(data, chunk)) return FALSE;
        data += chunk;
        length -= chunk;
    }
    return TRUE;
}
