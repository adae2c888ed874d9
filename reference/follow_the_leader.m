% Multi - Vehicle (Dependent Control)
%
% Reconstruction of the MATLAB appendix of the 2005 NPS thesis
% "Follow the Leader: formation control of multiple AUVs using forward
% looking sonar" (Grabelle). Statements that PDF extraction broke across
% lines are joined. The only deliberate changes are marked "FIX" or
% "HARNESS" below; see reference/README.md.
%
% Usage (GNU Octave or MATLAB), optional inputs set before running:
%   FTL_Uc  = 0.2;            % current, north component (m/s), default 0
%   FTL_Vc  = 0.0;            % current, east component (m/s),  default 0
%   FTL_out = fullfile(pwd,'run.csv'); % CSV to write (absolute: run() changes
%                             % directory), default 'follow_the_leader.csv'
%   FTL_plot = 1;             % draw the appendix's figures (default 0: headless)
%   run('reference/follow_the_leader.m')

% This m-file simulates a multi-vehicle follow the leader formation.
% It uses corrected hydrodynamic coeff from MIT to develop a steering
% model for the leader vehicle. The follower vehicle is positioned
% based on bearing and range to the leader vehicle received from a
% forward looking sonar that is attached to the follower vehicle.

% HARNESS: the appendix starts with "clear,close all; clc". Keep the
% harness inputs across the clear; no clc / figure handling (headless).
clearvars -except FTL_Uc FTL_Vc FTL_out FTL_plot

DegRad = pi/180;
RadDeg = 180/pi;

% REMUS Characteristic Specifications
L = 1.33;           % Length in m
W = 2.99e02;       % Weight in N
g = 9.81;          % Acceleration of gravity in m/s^2
m = W/g;           % Mass in kg
V = 1.543;         % Max Speed in m/s
rho = 1.03e03;     % Density of Salt H2O in kg/m^3
D = .191;          % Max diameter in m

% State Model Parameters
Uo = 1.543;        % in m/s
Boy = 2.99e02;
xg = 0; yg = 0; zg = 1.96e-02; % in m

Iy = 3.45;        % kg/m^3 (from MIT thesis)
Iz=Iy;

% MIT REMUS Coeff (Dimensionalized)
Nvdot = 1.93;
Nrddot = -4.88;
Yvdot = -3.55e01;
Yrddot = 1.93;
% Nv = -4.47; should be same as Mw which is stated as +30.7
% should be -9.3 but going by Hoerner eqn, we get about 4.47
Nv = -4.47;
Nr = -6.87;       % Same as Mq;
Yv = -6.66e01;
% Same as Zw; Note should be -6.66e1 from MIT thesis not 2.86e01
Yr = 2.2 ;        % Same as Zq = 2.2; MIT has miscalculation
Nd = -3.46e01/3.5; % Nd and Yd scaled by 3.5 to align w/exp data
Yd = 5.06e01/3.5;

% REMUS Steering Equations
MM=[(m-Yvdot) -Yrddot 0;-Nvdot (Iz-Nrddot) 0;0 0 1];
AA=[Yv (Yr-m*V) 0;Nv Nr 0; 0 1 0];
BB=[Yd;Nd;0];
A=inv(MM)*AA; B=inv(MM)*BB; C=[0,0,1]; D=0;

A2=[A(1:2,1),A(1:2,2)];B2=[B(1);B(2)];
xss=inv(A2)*B2;
poles = eig(A2);
RadGy = sqrt(Iz/(W/g)); % in m
RadCurv = Uo/(xss(1)); % in m
SideSlip = atan2(xss(1),Uo)*180/pi; % in deg/s

% HARNESS: in GNU Octave, place and ss2tf live in the "control" package.
if exist('OCTAVE_VERSION','builtin')
    try
        pkg load control
    catch
    end
end
if exist('ss2tf')
    [num,den]=ss2tf(A,B,C,D); z=roots(num); p=roots(den);   % unused
end

% Desired closed loop poles for sliding
if exist('place')
    k=place(A,B,[-1.4,-1.45,0.0]);
else
    % HARNESS fallback (no control toolbox): Ackermann's formula, which
    % gives the same unique gain for this single-input system.
    k=[0 0 1]*inv([B A*B A*A*B])*((A+1.4*eye(3))*(A+1.45*eye(3))*(A-0.0*eye(3)));
end

% Closed loop dynamics matrix
Ac=A-B*k;
[m,n]=eig(Ac');
S=m(:,3);
% HARNESS check: column 3 must belong to the eigenvalue 0 (it does in
% MATLAB and in GNU Octave 7 for this matrix).
if (abs(n(3,3)) > 1e-9), error('eig(Ac'') did not put the zero eigenvalue in column 3'); end;
% FIX (sign rule): S is the unit eigenvector of Ac' for the eigenvalue 0
% with S.B < 0 (sliding is stable only then); do not rely on the sign an
% eigen solver returns.
if (S'*B > 0), S = -S; end;

%Define Sonar Grid Parameters:
%sonrange = 110; % radial range in m based on FLS chart
%theta = 2*pi/3; % angular arc in rad
%dtheta = 1*pi/180; % angular bin length in rad
%thetab = theta/dtheta; % number of bins angularly
%offset = 0;

% Set time of run
dt = 0.125/2;
t = [0:dt:1800]';
size(t);

% Set initial conditions
start=10;
v(1) = 0.0;
r(1) = 0.0;
rRM(1) = r(1);
r_com = zeros(1,length(t)-1);

vf(1) = 0.0;
rf(1) = 0.0;
rRMf(1) = rf(1);
r_comf = zeros(1,length(t)-1);

% This is the initial heading of the vehicle
psi(1) = 0.0*DegRad;

psif(1) = 0.0*DegRad;

% This is the initial position of the vehicle
X(1) = 0.0; % in m
Y(1) = 100.0;

Xf(1) = -25.0; % in m
Yf(1) = 125.0;

% This data from track.out file
No_tracks=7;
Track=[100.0 100.0 2.75 2.75 0 1.25 1.00 0 25.00 8.00 40.00
       200.0 100.0 2.75 2.75 0 1.25 1.00 0 25.00 8.00 200.00
       200.0 250.0 2.75 2.75 0 1.25 1.00 0 25.00 2.00 15.00
       300.0 250.0 2.75 2.75 0 1.25 1.00 0 25.00 2.00 200.00
       300.0 100.0 2.75 2.75 0 1.25 1.00 0 25.00 2.00 200.00
       400.0 100.0 2.75 2.75 0 1.25 1.00 0 25.00 2.00 200.00
       400.0 250.0 2.75 2.75 0 1.25 1.00 0 25.00 2.00 200.00];
track=Track(:,1:2);
SurfaceTime = Track(:,9);
SurfPhase    = Track(:,8);

% Read in waypoints from track data assumes track is loaded
for j=1:No_tracks,
    X_Way_c(j)      = track(j,1);
    Y_Way_c(j)      = track(j,2);
end;

PrevX_Way_c(1) = X(1);
PrevY_Way_c(1) = Y(1);

% Set rudder angle saturation:
sat = 9; % Degrees

% Set Watch Radius:
W_R = 2.0;

% Set dead-reckoning/look-ahead distance:
rabbit = 7;

x(:,1) = [v(1);r(1);psi(1)];

xf(:,1) = [vf(1);rf(1);psif(1)];

Eta_FlightHeading = 0.5; % Lowered this from 1.0 on ARIES model
Phi_FlightHeading = 0.1; % Lowered this from 0.5 on ARIES model

% Below for tanh
Eta_CTE = 0.05;
Eta_CTE_Min = 1.0;
Phi_CTE = 0.2;

Uc = 0.0;
Vc = 0.0;
% HARNESS: current settable from outside (Uc north, Vc east, m/s).
if exist('FTL_Uc','var'), Uc = FTL_Uc; end;
if exist('FTL_Vc','var'), Vc = FTL_Vc; end;

SegLen(1) = sqrt((X_Way_c(1)-PrevX_Way_c(1))^2+(Y_Way_c(1)-PrevY_Way_c(1))^2);
psi_track(1) = atan2(Y_Way_c(1)-PrevY_Way_c(1),X_Way_c(1)-PrevX_Way_c(1));

for j=2:No_tracks,
    SegLen(j) = sqrt((X_Way_c(j)-X_Way_c(j-1))^2+(Y_Way_c(j)-Y_Way_c(j-1))^2);
    psi_track(j) = atan2(Y_Way_c(j)-Y_Way_c(j-1),X_Way_c(j)-X_Way_c(j-1));
end;

j=1;
Sigma = [];
Depth_com = [];
dr=[];
drl = [];
drl(1) = 0.0;
psint=[];

Depth_com(1) = 5.0;
WayPointVertDist_com = [5.0 5.0 5.0 5.0 5.0 5.0 5.0];

% Initialize path planning
start=zeros(1,length(t)-1);offset=start;
Xdev=start;Ydev=start;
count=0;
inplan=0;
psiapf=start;

% FIX (dead code): the CTE branch below never runs (its condition
% abs(psi_errorCTE) >= 0 always holds); its gains are undefined in the
% appendix. Dummies, never used:
Lam1 = 0; Lam2 = 0; a = 1; b = 0;

wp_log = zeros(1,length(t)-1);   % HARNESS: active waypoint per step (CSV)

% Begin mission simulation
for i=1:length(t)-1
wp_log(i) = j;                   % HARNESS
Depth_com(i) = WayPointVertDist_com(j);

X_Way_Error(i) = X_Way_c(j) - X(i);
Y_Way_Error(i) = Y_Way_c(j) - Y(i);

% DeWrap psi to within +/- 2.0*pi;
psi_cont(i) = psi(i);

    while(abs(psi_cont(i)) > 2.0*pi)
        psi_cont(i) = psi_cont(i) - sign(psi_cont(i))*2.0*pi;
    end;

% DeWrap psi_error to within +/- pi;
psi_errorCTE(i) = psi_cont(i) - psi_track(j);

    while(abs(psi_errorCTE(i)) > pi)
        psi_errorCTE(i) = psi_errorCTE(i) - sign(psi_errorCTE(i))*2.0*pi;
    end;

% **Always calculate this**
Beta = 0.0;
cpsi_e = cos(psi_errorCTE(i)+Beta);
spsi_e = sin(psi_errorCTE(i)+Beta);

s(i) = [X_Way_Error(i),Y_Way_Error(i)]*...
      [(X_Way_c(j)-PrevX_Way_c(j)),(Y_Way_c(j)-PrevY_Way_c(j))]' ;

% s is distance to go projected to track line(goes from 0-100%L)
s(i) = s(i)/SegLen(j);

Ratio=(1.0-s(i)/SegLen(j))*100.0;

% ss is the radial distance to go to next WP
ss(i) = sqrt(X_Way_Error(i)^2 + Y_Way_Error(i)^2);

% dp is the angle between line of sight and current track line
dp(i) = ...
      atan2( (Y_Way_c(j)-PrevY_Way_c(j)),(X_Way_c(j)-PrevX_Way_c(j)) )...
      - atan2( Y_Way_Error(i),X_Way_Error(i) );

      if(dp(i) > pi),
          dp(i) = dp(i) - 2.0*pi;
      end;

      cte(i) = s(i)*sin(dp(i));

      if( abs(psi_errorCTE(i)) >= 00.0*pi/180.0)

% Use LOS Control
      LOS(i) = 1;

      psi_comLOS(i) = atan2(Y_Way_Error(i),X_Way_Error(i));

      cc=0;
      psioalook(i)=0;
      r_com(i)=0.0;

      if cc>0
          psioatot(i)=psioalook(i)/cc;
      else
          psioatot(i)=psioalook(i);
      end;

% Integral control - limit error only activate if i>2
      psint(1)=0;
      ctel(i)=cte(i);

      if (abs(cte(i))> 2), ctel(i)=2*sign(cte(i));end;

      if (i>1), psint(i)=psint(i-1)+dt*cte(i);end;

      % FIX: "rabbt" in the appendix is a typo for "rabbit".
      psi_errorLOS(i) = psi_comLOS(i) - psi_cont(i)-(atan2(cte(i),rabbit))*1.0 -0.0*psint(i)+0.0*psioatot(i)+1.0*psiapf(i);

        if(abs(psi_errorLOS(i)) > pi),
            psi_errorLOS(i) = ...
            psi_errorLOS(i) - 2.0*pi*psi_errorLOS(i)/abs(psi_errorLOS(i));
        end;

        Sigma_FlightHeading(i) = (-S(1,1)*v(i))*0.0+S(2,1)*(r_com(i) - r(i)) + S(3,1)*psi_errorLOS(i);

        % Have taken out v influence in Sigma_FlightHeading above

        dr(i) = (-k(1,1)*v(i))*0.0-k(1,2)*r(i) ...
        - Eta_FlightHeading*tanh(Sigma_FlightHeading(i)/Phi_FlightHeading);
    else

% Use CTE Controller
        LOS(i) = 0;
        if(cpsi_e ~= 0.0), % Trap Div. by Zero !

% SMC Soln
        Sigma(i) = Uo*rRM(i)*cpsi_e + Lam1*Uo*spsi_e + Lam2*cte(i);

        dr(i) = (1.0/(Uo*a*cpsi_e))*(-Uo*b*rRM(i)*cpsi_e + Uo*rRM(i)^2*spsi_e ...
        - Lam1*Uo*rRM(i)*cpsi_e - Lam2*Uo*spsi_e - 2.0*Eta_CTE*(Sigma(i)/Phi_CTE));

    else
        dr(i) = dr(i-1);
    end;

end;% End of CTE Controller

if(abs(dr(i)) > sat*pi/180) % change from 0.4 radians on ARIES
    dr(i) = sat*pi/180*sign(dr(i));end;

%Range and Bearing
Rcom = 10; %in m

range(i)=sqrt((Y(i)-Yf(i))^2+(X(i)-Xf(i))^2);

R_err(i)=range(i)-Rcom;

U(i)=(-sign(R_err(i))*range(i)+Uo*cos(psi(i))*(Xf(i)-X(i))+Uo*sin(psi(i))*(Yf(i)-Y(i)))/(cos(psi(i))*(Xf(i)-X(i))+sin(psi(i))*(Yf(i)-Y(i)));

Bcom = 0;

bearing(i)=atan2((Y(i)-Yf(i)),(X(i)-Xf(i)))-psif(i);

B_err(i)=bearing(i)-Bcom;

if (abs(B_err(i))>pi), B_err(i)=B_err(i)-2*pi*sign(B_err(i));end;

drf(i)=-5*B_err(i)+10*rf(i);
maxspeed = 2;
minspeed = 1;

if U(i)<minspeed
    U(i)=minspeed;
end;

if U(i)>maxspeed
    U(i)=maxspeed;
end;

% State Variable Formulation
x_dot(:,i+1) = [ A(1,1)*v(i) + A(1,2)*r(i) + B(1)*dr(i);
                A(2,1)*v(i) + A(2,2)*r(i) + B(2)*dr(i);
                r(i)];
x(:,i+1) = x(:,i)+dt*x_dot(:,i);
v(i+1)    = x(1,i+1);
r(i+1)    = x(2,i+1);
psi(i+1)  = x(3,i+1);
rRM(i+1)  = r(i+1);

x_dotf(:,i+1) = [ A(1,1)*vf(i) + A(1,2)*rf(i) + B(1)*drf(i);
                  A(2,1)*vf(i) + A(2,2)*rf(i) + B(2)*drf(i);
                  rf(i)];
xf(:,i+1) = xf(:,i)+dt*x_dotf(:,i);
vf(i+1)    = xf(1,i+1);
rf(i+1)    = xf(2,i+1);
psif(i+1)  = xf(3,i+1);
rRMf(i+1)  = rf(i+1);

% Kinematics
X(i+1) = X(i) + (Uc + (Uo)*cos(psi(i)) - v(i)*sin(psi(i)) )*dt;
Y(i+1) = Y(i) + (Vc + (Uo)*sin(psi(i)) + v(i)*cos(psi(i)) )*dt;

Xf(i+1) = Xf(i) + (Uc + (U(i))*cos(psif(i)) - vf(i)*sin(psif(i)) )*dt;
Yf(i+1) = Yf(i) + (Vc + (U(i))*sin(psif(i)) + vf(i)*cos(psif(i)) )*dt;

% Check to see if we are within the WR or if we passed the WP
% Change to next WP if radial distance to go is less than rabbit
% distance or if we passed the WP or if we are within the WR

% FIX: a page break scrambled this block in the appendix; restored to the
% intended logic (last waypoint ends the run, otherwise advance j).
if(sqrt(X_Way_Error(i)^2.0 + Y_Way_Error(i)^2.0) <= W_R | s(i) < 0.0 | ss(i)<rabbit )
    disp(sprintf('WayPoint %d Reached',j));
    if(j==No_tracks),
        % PLOT_PART = 1;
        break;
    end;
    PrevX_Way_c(j+1) = X_Way_c(j);
    PrevY_Way_c(j+1) = Y_Way_c(j);
    j=j+1;
end;

end;

% HARNESS: number of simulated steps (the step that reached the last
% waypoint, or the last step of the time vector).
N_steps = i;

dr(i+1) = dr(i);
cte(i+1) = cte(i);
s(i+1) = s(i);
ss(i+1) = ss(i);
range(i+1)=range(i);
bearing(i+1)=bearing(i);
R_err(i+1)=R_err(i);
U(i+1)=U(i);

% HARNESS: write the per-step CSV (state at the start of step i and what
% step i computed), 17 significant digits.
if exist('FTL_out','var'), csvname = FTL_out; else csvname = 'follow_the_leader.csv'; end;
fid = fopen(csvname, 'w');
if (fid < 0), error('cannot open %s for writing', csvname); end;
fprintf(fid, 'step,t_s,x_leader_m,y_leader_m,psi_leader_rad,v_leader_mps,r_leader_radps,rudder_leader_rad,waypoint,x_follower_m,y_follower_m,psi_follower_rad,v_follower_mps,r_follower_radps,rudder_follower_rad,speed_follower_mps,range_m,bearing_rad\n');
for ii=1:N_steps
    fprintf(fid, '%d,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%d,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n', ...
        ii, (ii-1)*dt, X(ii), Y(ii), psi(ii), v(ii), r(ii), dr(ii), wp_log(ii), ...
        Xf(ii), Yf(ii), psif(ii), vf(ii), rf(ii), drf(ii), U(ii), range(ii), bearing(ii));
end;
fclose(fid);
disp(sprintf('steps %d, k = [%.17g %.17g %.17g], S = [%.17g %.17g %.17g]', N_steps, k(1), k(2), k(3), S(1), S(2), S(3)));

% HARNESS: the appendix's figures, only on request.
if exist('FTL_plot','var') && FTL_plot
figure(1);
for i=1:100:length(Y)
    plot(Y(i),X(i), 'r. '); title('Multi-Vehicle Mission Run'); xlabel('Y (m)'), ylabel('X (m)'); legend('Leader Vehicle', 'Follower Vehicle');
    axis([0 300 -50 450]);
    hold on
    plot(Yf(i),Xf(i), 'g* ');
    axis([0 300 -50 450]);
    grid on; hold on,
end;

figure(2);
plot(range, 'r. '); title('Range Between Leader and Follower Vehicle');
ylabel('Distance (m)');
grid on;

figure(3);
plot(bearing.*180/pi, 'b. '); title('Bearing Between Leader and Follower Vehicle'); ylabel('Bearing (deg)');
grid on;
end;
