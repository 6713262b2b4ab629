# Least-squares fit x(t) ~= A cos(W t) + B sin(W t) over t >= T0 of a
# fracdamp CSV (t,x,v); prints the relative error of sqrt(A^2+B^2) against
# |H(W)| = 1 / |w0^2 - W^2 + c (iW)^a| of the linear oscillator.
# usage: awk -F, -v W=.. -v a=.. -v T0=.. [-v c=1 -v w0=1] -f amplitude.awk FILE
BEGIN { if (c == "") c = 1; if (w0 == "") w0 = 1; pi = atan2(0, -1) }
NR > 1 && $1 >= T0 {
    co = cos(W * $1); si = sin(W * $1)
    sxc += $2 * co; sxs += $2 * si; scc += co * co; sss += si * si; scs += co * si
}
END {
    det = scc * sss - scs * scs
    A = (sxc * sss - sxs * scs) / det; B = (sxs * scc - sxc * scs) / det
    re = w0 * w0 - W * W + c * W ^ a * cos(a * pi / 2); im = c * W ^ a * sin(a * pi / 2)
    printf "%.6e\n", sqrt(A * A + B * B) * sqrt(re * re + im * im) - 1
}
