// The hull's motion chain in the basin (issue 32): the optical tracker's pose (QTM, the same
// inputs ReadTracking reads: an input may be linked to several PLC variables) and the IMU on
// the hull, fused by FB_SurgeFusion into fSurge_m, the surge a basin sends the FEM. The twin
// writes the settings from rthmt_mj/rig/fusion.py at start-up. The hull package runs it as a
// task before MAIN (rigs/hull/rig.toml [plc]); it writes fSurge_m into GVL.SurgePosFused, which
// ReadSurgePos sends on instead of the filtered optical surge when GVL.bUseFused, which it
// sets from bSendFused (the scenario's tracking.chain = "fusion", written at start-up;
// docs/explanation/in-water.md).
PROGRAM ReadMotion
VAR
    nFrame AT %I* : UDINT;
    fX_mm AT %I* : REAL;
    fPitch_deg AT %I* : REAL;
    fResidual_mm AT %I* : REAL;
    nImuSample AT %I* : UDINT;
    fAccX AT %I* : REAL; // m/s2, the IMU's specific force along the hull's x axis
    fGyroY AT %I* : REAL; // rad/s
    fbFusion : FB_SurgeFusion;
    bFusion : BOOL := TRUE;
    fBandwidth_Hz : LREAL := 0.5;
    fPitchCrossover_Hz : LREAL := 0.2;
    fFrameLatency_s : LREAL := 0.007;
    fImuLatency_s : LREAL := 0.0035;
    fMaxResidual_mm : LREAL := 2.0;
    fGate_m : LREAL := 0.01;
    nHoldCycles : UDINT := 60;
    // the switch: send the fused surge on (the twin writes it from tracking.chain)
    bSendFused : BOOL := FALSE;
    fSurge_m : LREAL;
    bHold : BOOL;
END_VAR

fbFusion(nFrame := nFrame, fOptX_m := REAL_TO_LREAL(fX_mm) * 0.001,
         fOptPitch_rad := REAL_TO_LREAL(fPitch_deg) * 3.141592653589793 / 180.0,
         fResidual_mm := REAL_TO_LREAL(fResidual_mm), nImuSample := nImuSample,
         fAccX_m_per_s2 := REAL_TO_LREAL(fAccX), fGyroY_rad_per_s := REAL_TO_LREAL(fGyroY),
         bEnable := bFusion, fCycle_s := 0.001, fBandwidth_Hz := fBandwidth_Hz,
         fPitchCrossover_Hz := fPitchCrossover_Hz, fFrameLatency_s := fFrameLatency_s,
         fImuLatency_s := fImuLatency_s, fMaxResidual_mm := fMaxResidual_mm,
         fGate_m := fGate_m, nHoldCycles := nHoldCycles);
fSurge_m := fbFusion.fSurge_m;
bHold := fbFusion.bHold;
GVL.SurgePosFused := fSurge_m;
GVL.bUseFused := bSendFused;
END_PROGRAM
