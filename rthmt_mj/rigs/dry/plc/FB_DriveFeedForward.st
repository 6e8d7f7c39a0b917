// Added (issue 17, compensator b): model-based feed-forward of the mooring drive. The drive
// follows its set point r as G(s) = 1 / (1 + tau s) (identified from a drive_sine run: its
// lag; docs/explanation/compensation.md). SurgeForce's set point is r = x_d + (F_target - F) / S, which
// with F's dependence on the drive (k1) is r = (1 - k1/S) x_d + (k1/S) x_d*, x_d* the drive
// position at which the springs give F_target (fDesired_m). With the drive's inverse
// 1/G = 1 + tau s, the set point r + tau dx_d*/dt makes x_d = x_d* in the model: fLead_m =
// fLag_s times the rate of x_d*, the rate from a second-order filter (fFilter_Hz, damping
// 0.7; the force target steps every FEM sub-step, so a raw difference would hammer the
// drive). A phase lead for the drive's lag. bEnable = FALSE: fLead_m = 0 (the filter keeps
// running, so switching on makes no jump).
FUNCTION_BLOCK FB_DriveFeedForward
VAR_INPUT
    fDesired_m : LREAL; // x_d*: the drive position that gives the force target
    bEnable : BOOL := FALSE;
    fLag_s : LREAL := 0.0133; // tau of G(s)
    fFilter_Hz : LREAL := 15.0;
    fMaxLead_m : LREAL := 0.02; // the lead is clamped to +-this
    fCycle_s : LREAL := 0.001;
END_VAR
VAR_OUTPUT
    fLead_m : LREAL;
    fRate_m_per_s : LREAL;
END_VAR
VAR
    fPos : LREAL;
    bStarted : BOOL;
    w, acc : LREAL;
END_VAR

IF NOT bStarted THEN
    fPos := fDesired_m;
    bStarted := TRUE;
END_IF
w := 2.0 * 3.141592653589793 * fFilter_Hz;
acc := w * w * (fDesired_m - fPos) - 1.4 * w * fRate_m_per_s;
fRate_m_per_s := fRate_m_per_s + acc * fCycle_s;
fPos := fPos + fRate_m_per_s * fCycle_s;
IF bEnable THEN
    fLead_m := MAX(-fMaxLead_m, MIN(fMaxLead_m, fLag_s * fRate_m_per_s));
ELSE
    fLead_m := 0.0;
END_IF
END_FUNCTION_BLOCK
