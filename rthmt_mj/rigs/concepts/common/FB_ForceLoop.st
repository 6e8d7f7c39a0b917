// Force loop of an actuator (issue 18): out = Kff * set point + feed-forward + Kp e + Ki int(e),
// e = set point - actual. The integral stops while the output saturates (conditional
// integration anti-windup). bClosed = FALSE passes the set point and the feed-forward through
// (open loop), as a lab runs it to see what the loop buys.
FUNCTION_BLOCK FB_ForceLoop
VAR_INPUT
    bEnable : BOOL;
    bClosed : BOOL := TRUE;
    fSetpoint : LREAL; // the quantity asked (N)
    fActual : LREAL; // the quantity measured (N)
    fFeedForward : LREAL; // added to the output, in the output's unit
    fKff : LREAL := 1.0; // gain of the set point in the output
    fKp : LREAL; // output per N of error
    fKi : LREAL; // 1/s
    fCycle_s : LREAL := 0.001; // the task cycle
    fOutMin : LREAL := -1.0E6;
    fOutMax : LREAL := 1.0E6;
END_VAR
VAR_OUTPUT
    fOut : LREAL;
    fError : LREAL;
    bSaturated : BOOL;
END_VAR
VAR
    fIntegral : LREAL;
    fUnsat : LREAL;
    fStep : LREAL;
END_VAR

IF NOT bEnable THEN
    fIntegral := 0.0;
    fOut := 0.0;
    fError := 0.0;
    bSaturated := FALSE;
    RETURN;
END_IF
fError := fSetpoint - fActual;
IF bClosed THEN
    fStep := fKi * fError * fCycle_s;
    fUnsat := fKff * fSetpoint + fFeedForward + fKp * fError + fIntegral + fStep;
ELSE
    fIntegral := 0.0;
    fStep := 0.0;
    fUnsat := fKff * fSetpoint + fFeedForward;
END_IF
IF fUnsat > fOutMax THEN
    fOut := fOutMax;
    bSaturated := TRUE;
ELSIF fUnsat < fOutMin THEN
    fOut := fOutMin;
    bSaturated := TRUE;
ELSE
    fOut := fUnsat;
    bSaturated := FALSE;
    fIntegral := fIntegral + fStep;
END_IF
END_FUNCTION_BLOCK
