/*
 * A test-only stand-in for Windows' bcryptprimitives.dll, for running the
 * Windows builds under Wine 8, which does not have one.
 *
 * Rust's standard library (1.78 and later) takes its random seeds from
 * ProcessPrng in bcryptprimitives.dll, present on every Windows 10 and
 * later. This file forwards ProcessPrng to BCryptGenRandom with the system's
 * preferred generator, which Wine implements. tools/cross/run-wine builds it
 * next to the executable it runs; it is never shipped in an FMU.
 */
#include <windows.h>
#include <bcrypt.h>

__declspec(dllexport) BOOL WINAPI ProcessPrng(PBYTE data, SIZE_T size)
{
    while (size > 0) {
        ULONG chunk = size > 0x40000000 ? 0x40000000 : (ULONG)size;
        if (!BCRYPT_SUCCESS(BCryptGenRandom(NULL, data, chunk, BCRYPT_USE_SYSTEM_PREFERRED_RNG)))
            return FALSE;
        data += chunk;
        size -= chunk;
    }
    return TRUE;
}
