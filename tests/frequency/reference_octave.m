% Reference margins for tests/frequency/octave_margins_test.cpp, computed
% with GNU Octave's control package (margin), on the same loops:
%   octave --no-gui --quiet tests/frequency/reference_octave.m
% prints one line per loop: name gm pm wpc wgc (gm a ratio, pm degrees,
% frequencies rad/s; Inf where a margin does not exist).
pkg load control
format long
A = [0 1; -1.9512e7 -57018]; B = [0.00591; -333.55]; C = [1 0];
T = 6.173e6;
P = ss(A, B, C, 0);
function show(name, L)
  [gm, pm, wpc, wgc] = margin(L);
  printf("%s %.17g %.17g %.17g %.17g\n", name, gm, pm, wpc, wgc);
end
% the paper's plant under PI, continuous
show("paper_pi_continuous", T * (10.3147 + tf(6.0e3, [1 0])) * P);
% sampled: ZOH plant, the digital PID as pid::step runs it,
% C(z) = kp + ki dt / (z - 1) + kd (z - 1) / ((tf + dt) z - tf)
function L = sampled_loop(P, T, kp, ki, kd, tfl, dt)
  Pd = c2d(P, dt, 'zoh');
  z = tf('z', dt);
  Cz = kp + ki * dt / (z - 1);
  if kd != 0
    Cz = Cz + kd * (z - 1) / ((tfl + dt) * z - tfl);
  end
  L = T * Cz * Pd;
end
show("paper_pi_1mhz", sampled_loop(P, T, 10.3147, 6.0e3, 0, 0, 1e-6));
show("paper_tuned_100khz", sampled_loop(P, T, 4.5599, 2.0e4, 0, 5e-5, 1e-5));
show("paper_pid_1mhz", sampled_loop(P, T, 2.0, 8.0e3, 1e-6, 5e-5, 1e-6));
% On these two 1 MHz loops margin reports no gain crossover (pm 180 at NaN),
% yet |L| crosses 1 well below Nyquist: Octave's own freqresp at the
% crossover sloop finds gives |L| and the phase margin 180 + arg L.
function at(name, L, w)
  h = freqresp(L, w);
  printf("%s at %.17g: |L| %.17g pm %.17g\n", name, w, abs(h), 180 + angle(h) * 180 / pi);
end
at("paper_pi_1mhz", sampled_loop(P, T, 10.3147, 6.0e3, 0, 0, 1e-6), 374131.59996724204);
at("paper_pid_1mhz", sampled_loop(P, T, 2.0, 8.0e3, 1e-6, 5e-5, 1e-6), 47088.094080331168);
% 1/(s+1)^3 under a filtered PID, C(s) = kp + ki/s + kd s / (tf s + 1)
G = tf(1, [1 3 3 1]);
show("lag3_pid", (2 + tf(1, [1 0]) + tf([0.5 0], [0.05 1])) * G);
show("lag3_p5", 5 * G);
