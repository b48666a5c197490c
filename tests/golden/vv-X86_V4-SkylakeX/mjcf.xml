<mujoco model="4(2-UPS/PS+RPS) arm of Hu et al. (2015), Table I">
  <compiler angle="radian" autolimits="true"/>
  <option gravity="0 0 0" jacobian="dense">
    <flag contact="disable"/>
  </option>
  <default>
    <geom contype="0" conaffinity="0" density="1000"/>
  </default>
  <worldbody>
    <body name="m1_base">
      <geom type="capsule" fromto="0.9526279441628825 -0.55 0.0 0.0 1.1 0.0" size="0.022000000000000002" rgba="0.3 0.3 0.3 1"/>
      <geom type="capsule" fromto="0.0 1.1 0.0 -0.9526279441628825 -0.55 0.0" size="0.022000000000000002" rgba="0.3 0.3 0.3 1"/>
      <geom type="capsule" fromto="-0.9526279441628825 -0.55 0.0 0.9526279441628825 -0.55 0.0" size="0.022000000000000002" rgba="0.3 0.3 0.3 1"/>
      <body name="m1_leg1" pos="0.9526279441628825 -0.55 0.0">
        <joint name="m1_u1a" type="hinge" axis="0.5 0.8660254037844386 -0.0"/>
        <joint name="m1_u1b" type="hinge" axis="0.8660254037844386 -0.5 0.0"/>
        <geom type="capsule" fromto="0 0 0 0 0 0.6050000000000001" size="0.022000000000000002" rgba="0.35 0.45 0.75 1"/>
        <body name="m1_rod1">
          <joint name="m1_p1" type="slide" axis="0 0 1"/>
          <geom type="capsule" fromto="0 0 -0.6050000000000001 0 0 0" size="0.013200000000000002" rgba="0.8 0.8 0.85 1"/>
          <site name="m1_tip1" size="0.033"/>
        </body>
      </body>
      <body name="m1_leg2" pos="0.0 1.1 0.0">
        <joint name="m1_r2" type="hinge" axis="1 0 0"/>
        <geom type="capsule" fromto="0 0 0 0 0 0.7150000000000001" size="0.022000000000000002" rgba="0.35 0.45 0.75 1"/>
        <body name="m1_rod2">
          <joint name="m1_p2" type="slide" axis="0 0 1"/>
          <geom type="capsule" fromto="0 0 -0.7150000000000001 0 0 0" size="0.013200000000000002" rgba="0.8 0.8 0.85 1"/>
          <site name="m1_tip2" size="0.033"/>
        </body>
      </body>
      <body name="m1_leg3" pos="-0.9526279441628825 -0.55 0.0">
        <joint name="m1_u3a" type="hinge" axis="0.5 -0.8660254037844386 0.0"/>
        <joint name="m1_u3b" type="hinge" axis="-0.8660254037844386 -0.5 0.0"/>
        <geom type="capsule" fromto="0 0 0 0 0 0.77" size="0.022000000000000002" rgba="0.35 0.45 0.75 1"/>
        <body name="m1_rod3">
          <joint name="m1_p3" type="slide" axis="0 0 1"/>
          <geom type="capsule" fromto="0 0 -0.77 0 0 0" size="0.013200000000000002" rgba="0.8 0.8 0.85 1"/>
          <site name="m1_tip3" size="0.033"/>
        </body>
      </body>
      <geom type="capsule" fromto="0 0 0 0 0 0.6333333333333334" size="0.033" rgba="0.6 0.3 0.3 1"/>
      <body name="m1_ps">
        <joint name="m1_pz" type="slide" axis="0 0 1"/>
        <geom type="capsule" fromto="0 0 -0.6966666666666668 0 0 0" size="0.022000000000000002" rgba="0.8 0.5 0.5 1"/>
        <body name="m1_platform">
          <joint name="m1_s" type="ball"/>
          <geom type="capsule" fromto="0.7794228634059948 -0.45 0.0 0.0 0.9 0.0" size="0.022000000000000002" rgba="0.75 0.6 0.2 1"/>
          <geom type="capsule" fromto="0.0 0.9 0.0 -0.7794228634059948 -0.45 0.0" size="0.022000000000000002" rgba="0.75 0.6 0.2 1"/>
          <geom type="capsule" fromto="-0.7794228634059948 -0.45 0.0 0.7794228634059948 -0.45 0.0" size="0.022000000000000002" rgba="0.75 0.6 0.2 1"/>
          <site name="m1_o" size="0.033"/>
          <site name="m1_b1" pos="0.7794228634059948 -0.45 0.0" size="0.033"/>
          <site name="m1_b2" pos="0.0 0.9 0.0" size="0.033"/>
          <site name="m1_b3" pos="-0.7794228634059948 -0.45 0.0" size="0.033"/>
          <body name="m2_base" quat="0.8660254037844387 0.0 0.0 0.49999999999999994">
            <geom type="capsule" fromto="0.8660254037844386 -0.5 0.0 0.0 1.0 0.0" size="0.02" rgba="0.3 0.3 0.3 1"/>
            <geom type="capsule" fromto="0.0 1.0 0.0 -0.8660254037844386 -0.5 0.0" size="0.02" rgba="0.3 0.3 0.3 1"/>
            <geom type="capsule" fromto="-0.8660254037844386 -0.5 0.0 0.8660254037844386 -0.5 0.0" size="0.02" rgba="0.3 0.3 0.3 1"/>
            <body name="m2_leg1" pos="0.8660254037844386 -0.5 0.0">
              <joint name="m2_u1a" type="hinge" axis="0.5 0.8660254037844386 -0.0"/>
              <joint name="m2_u1b" type="hinge" axis="0.8660254037844386 -0.5 0.0"/>
              <geom type="capsule" fromto="0 0 0 0 0 0.55" size="0.02" rgba="0.35 0.45 0.75 1"/>
              <body name="m2_rod1">
                <joint name="m2_p1" type="slide" axis="0 0 1"/>
                <geom type="capsule" fromto="0 0 -0.55 0 0 0" size="0.012" rgba="0.8 0.8 0.85 1"/>
                <site name="m2_tip1" size="0.03"/>
              </body>
            </body>
            <body name="m2_leg2" pos="0.0 1.0 0.0">
              <joint name="m2_r2" type="hinge" axis="1 0 0"/>
              <geom type="capsule" fromto="0 0 0 0 0 0.66" size="0.02" rgba="0.35 0.45 0.75 1"/>
              <body name="m2_rod2">
                <joint name="m2_p2" type="slide" axis="0 0 1"/>
                <geom type="capsule" fromto="0 0 -0.66 0 0 0" size="0.012" rgba="0.8 0.8 0.85 1"/>
                <site name="m2_tip2" size="0.03"/>
              </body>
            </body>
            <body name="m2_leg3" pos="-0.8660254037844386 -0.5 0.0">
              <joint name="m2_u3a" type="hinge" axis="0.5 -0.8660254037844386 0.0"/>
              <joint name="m2_u3b" type="hinge" axis="-0.8660254037844386 -0.5 0.0"/>
              <geom type="capsule" fromto="0 0 0 0 0 0.7150000000000001" size="0.02" rgba="0.35 0.45 0.75 1"/>
              <body name="m2_rod3">
                <joint name="m2_p3" type="slide" axis="0 0 1"/>
                <geom type="capsule" fromto="0 0 -0.7150000000000001 0 0 0" size="0.012" rgba="0.8 0.8 0.85 1"/>
                <site name="m2_tip3" size="0.03"/>
              </body>
            </body>
            <geom type="capsule" fromto="0 0 0 0 0 0.5833333333333334" size="0.03" rgba="0.6 0.3 0.3 1"/>
            <body name="m2_ps">
              <joint name="m2_pz" type="slide" axis="0 0 1"/>
              <geom type="capsule" fromto="0 0 -0.6416666666666667 0 0 0" size="0.02" rgba="0.8 0.5 0.5 1"/>
              <body name="m2_platform">
                <joint name="m2_s" type="ball"/>
                <geom type="capsule" fromto="0.6928203230275509 -0.4 0.0 0.0 0.8 0.0" size="0.02" rgba="0.75 0.6 0.2 1"/>
                <geom type="capsule" fromto="0.0 0.8 0.0 -0.6928203230275509 -0.4 0.0" size="0.02" rgba="0.75 0.6 0.2 1"/>
                <geom type="capsule" fromto="-0.6928203230275509 -0.4 0.0 0.6928203230275509 -0.4 0.0" size="0.02" rgba="0.75 0.6 0.2 1"/>
                <site name="m2_o" size="0.03"/>
                <site name="m2_b1" pos="0.6928203230275509 -0.4 0.0" size="0.03"/>
                <site name="m2_b2" pos="0.0 0.8 0.0" size="0.03"/>
                <site name="m2_b3" pos="-0.6928203230275509 -0.4 0.0" size="0.03"/>
                <body name="m3_base" quat="0.8660254037844387 0.0 0.0 -0.49999999999999994">
                  <geom type="capsule" fromto="0.7794228634059948 -0.45 0.0 0.0 0.9 0.0" size="0.018000000000000002" rgba="0.3 0.3 0.3 1"/>
                  <geom type="capsule" fromto="0.0 0.9 0.0 -0.7794228634059948 -0.45 0.0" size="0.018000000000000002" rgba="0.3 0.3 0.3 1"/>
                  <geom type="capsule" fromto="-0.7794228634059948 -0.45 0.0 0.7794228634059948 -0.45 0.0" size="0.018000000000000002" rgba="0.3 0.3 0.3 1"/>
                  <body name="m3_leg1" pos="0.7794228634059948 -0.45 0.0">
                    <joint name="m3_u1a" type="hinge" axis="0.5 0.8660254037844386 -0.0"/>
                    <joint name="m3_u1b" type="hinge" axis="0.8660254037844386 -0.5 0.0"/>
                    <geom type="capsule" fromto="0 0 0 0 0 0.49500000000000005" size="0.018000000000000002" rgba="0.35 0.45 0.75 1"/>
                    <body name="m3_rod1">
                      <joint name="m3_p1" type="slide" axis="0 0 1"/>
                      <geom type="capsule" fromto="0 0 -0.49500000000000005 0 0 0" size="0.0108" rgba="0.8 0.8 0.85 1"/>
                      <site name="m3_tip1" size="0.027000000000000003"/>
                    </body>
                  </body>
                  <body name="m3_leg2" pos="0.0 0.9 0.0">
                    <joint name="m3_r2" type="hinge" axis="1 0 0"/>
                    <geom type="capsule" fromto="0 0 0 0 0 0.6050000000000001" size="0.018000000000000002" rgba="0.35 0.45 0.75 1"/>
                    <body name="m3_rod2">
                      <joint name="m3_p2" type="slide" axis="0 0 1"/>
                      <geom type="capsule" fromto="0 0 -0.6050000000000001 0 0 0" size="0.0108" rgba="0.8 0.8 0.85 1"/>
                      <site name="m3_tip2" size="0.027000000000000003"/>
                    </body>
                  </body>
                  <body name="m3_leg3" pos="-0.7794228634059948 -0.45 0.0">
                    <joint name="m3_u3a" type="hinge" axis="0.5 -0.8660254037844386 0.0"/>
                    <joint name="m3_u3b" type="hinge" axis="-0.8660254037844386 -0.5 0.0"/>
                    <geom type="capsule" fromto="0 0 0 0 0 0.66" size="0.018000000000000002" rgba="0.35 0.45 0.75 1"/>
                    <body name="m3_rod3">
                      <joint name="m3_p3" type="slide" axis="0 0 1"/>
                      <geom type="capsule" fromto="0 0 -0.66 0 0 0" size="0.0108" rgba="0.8 0.8 0.85 1"/>
                      <site name="m3_tip3" size="0.027000000000000003"/>
                    </body>
                  </body>
                  <geom type="capsule" fromto="0 0 0 0 0 0.5333333333333333" size="0.027000000000000003" rgba="0.6 0.3 0.3 1"/>
                  <body name="m3_ps">
                    <joint name="m3_pz" type="slide" axis="0 0 1"/>
                    <geom type="capsule" fromto="0 0 -0.5866666666666667 0 0 0" size="0.018000000000000002" rgba="0.8 0.5 0.5 1"/>
                    <body name="m3_platform">
                      <joint name="m3_s" type="ball"/>
                      <geom type="capsule" fromto="0.606217782649107 -0.35 0.0 0.0 0.7 0.0" size="0.018000000000000002" rgba="0.75 0.6 0.2 1"/>
                      <geom type="capsule" fromto="0.0 0.7 0.0 -0.606217782649107 -0.35 0.0" size="0.018000000000000002" rgba="0.75 0.6 0.2 1"/>
                      <geom type="capsule" fromto="-0.606217782649107 -0.35 0.0 0.606217782649107 -0.35 0.0" size="0.018000000000000002" rgba="0.75 0.6 0.2 1"/>
                      <site name="m3_o" size="0.027000000000000003"/>
                      <site name="m3_b1" pos="0.606217782649107 -0.35 0.0" size="0.027000000000000003"/>
                      <site name="m3_b2" pos="0.0 0.7 0.0" size="0.027000000000000003"/>
                      <site name="m3_b3" pos="-0.606217782649107 -0.35 0.0" size="0.027000000000000003"/>
                      <body name="m4_base" quat="0.8660254037844387 0.0 0.0 0.49999999999999994">
                        <geom type="capsule" fromto="0.6928203230275509 -0.4 0.0 0.0 0.8 0.0" size="0.016" rgba="0.3 0.3 0.3 1"/>
                        <geom type="capsule" fromto="0.0 0.8 0.0 -0.6928203230275509 -0.4 0.0" size="0.016" rgba="0.3 0.3 0.3 1"/>
                        <geom type="capsule" fromto="-0.6928203230275509 -0.4 0.0 0.6928203230275509 -0.4 0.0" size="0.016" rgba="0.3 0.3 0.3 1"/>
                        <body name="m4_leg1" pos="0.6928203230275509 -0.4 0.0">
                          <joint name="m4_u1a" type="hinge" axis="0.5 0.8660254037844386 -0.0"/>
                          <joint name="m4_u1b" type="hinge" axis="0.8660254037844386 -0.5 0.0"/>
                          <geom type="capsule" fromto="0 0 0 0 0 0.44000000000000006" size="0.016" rgba="0.35 0.45 0.75 1"/>
                          <body name="m4_rod1">
                            <joint name="m4_p1" type="slide" axis="0 0 1"/>
                            <geom type="capsule" fromto="0 0 -0.44000000000000006 0 0 0" size="0.0096" rgba="0.8 0.8 0.85 1"/>
                            <site name="m4_tip1" size="0.024"/>
                          </body>
                        </body>
                        <body name="m4_leg2" pos="0.0 0.8 0.0">
                          <joint name="m4_r2" type="hinge" axis="1 0 0"/>
                          <geom type="capsule" fromto="0 0 0 0 0 0.55" size="0.016" rgba="0.35 0.45 0.75 1"/>
                          <body name="m4_rod2">
                            <joint name="m4_p2" type="slide" axis="0 0 1"/>
                            <geom type="capsule" fromto="0 0 -0.55 0 0 0" size="0.0096" rgba="0.8 0.8 0.85 1"/>
                            <site name="m4_tip2" size="0.024"/>
                          </body>
                        </body>
                        <body name="m4_leg3" pos="-0.6928203230275509 -0.4 0.0">
                          <joint name="m4_u3a" type="hinge" axis="0.5 -0.8660254037844386 0.0"/>
                          <joint name="m4_u3b" type="hinge" axis="-0.8660254037844386 -0.5 0.0"/>
                          <geom type="capsule" fromto="0 0 0 0 0 0.6050000000000001" size="0.016" rgba="0.35 0.45 0.75 1"/>
                          <body name="m4_rod3">
                            <joint name="m4_p3" type="slide" axis="0 0 1"/>
                            <geom type="capsule" fromto="0 0 -0.6050000000000001 0 0 0" size="0.0096" rgba="0.8 0.8 0.85 1"/>
                            <site name="m4_tip3" size="0.024"/>
                          </body>
                        </body>
                        <geom type="capsule" fromto="0 0 0 0 0 0.4833333333333334" size="0.024" rgba="0.6 0.3 0.3 1"/>
                        <body name="m4_ps">
                          <joint name="m4_pz" type="slide" axis="0 0 1"/>
                          <geom type="capsule" fromto="0 0 -0.5316666666666667 0 0 0" size="0.016" rgba="0.8 0.5 0.5 1"/>
                          <body name="m4_platform">
                            <joint name="m4_s" type="ball"/>
                            <geom type="capsule" fromto="0.5196152422706631 -0.3 0.0 0.0 0.6 0.0" size="0.016" rgba="0.75 0.6 0.2 1"/>
                            <geom type="capsule" fromto="0.0 0.6 0.0 -0.5196152422706631 -0.3 0.0" size="0.016" rgba="0.75 0.6 0.2 1"/>
                            <geom type="capsule" fromto="-0.5196152422706631 -0.3 0.0 0.5196152422706631 -0.3 0.0" size="0.016" rgba="0.75 0.6 0.2 1"/>
                            <site name="m4_o" size="0.024"/>
                            <site name="m4_b1" pos="0.5196152422706631 -0.3 0.0" size="0.024"/>
                            <site name="m4_b2" pos="0.0 0.6 0.0" size="0.024"/>
                            <site name="m4_b3" pos="-0.5196152422706631 -0.3 0.0" size="0.024"/>
                          </body>
                        </body>
                      </body>
                    </body>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <equality>
    <connect name="m1_s1" site1="m1_tip1" site2="m1_b1"/>
    <joint name="m1_lock1" joint1="m1_p1" polycoef="1.1 0 0 0 0"/>
    <connect name="m1_s2" site1="m1_tip2" site2="m1_b2"/>
    <joint name="m1_lock2" joint1="m1_p2" polycoef="1.3 0 0 0 0"/>
    <connect name="m1_s3" site1="m1_tip3" site2="m1_b3"/>
    <joint name="m1_lock3" joint1="m1_p3" polycoef="1.4 0 0 0 0"/>
    <connect name="m2_s1" site1="m2_tip1" site2="m2_b1"/>
    <joint name="m2_lock1" joint1="m2_p1" polycoef="1.0 0 0 0 0"/>
    <connect name="m2_s2" site1="m2_tip2" site2="m2_b2"/>
    <joint name="m2_lock2" joint1="m2_p2" polycoef="1.2 0 0 0 0"/>
    <connect name="m2_s3" site1="m2_tip3" site2="m2_b3"/>
    <joint name="m2_lock3" joint1="m2_p3" polycoef="1.3 0 0 0 0"/>
    <connect name="m3_s1" site1="m3_tip1" site2="m3_b1"/>
    <joint name="m3_lock1" joint1="m3_p1" polycoef="0.9 0 0 0 0"/>
    <connect name="m3_s2" site1="m3_tip2" site2="m3_b2"/>
    <joint name="m3_lock2" joint1="m3_p2" polycoef="1.1 0 0 0 0"/>
    <connect name="m3_s3" site1="m3_tip3" site2="m3_b3"/>
    <joint name="m3_lock3" joint1="m3_p3" polycoef="1.2 0 0 0 0"/>
    <connect name="m4_s1" site1="m4_tip1" site2="m4_b1"/>
    <joint name="m4_lock1" joint1="m4_p1" polycoef="0.8 0 0 0 0"/>
    <connect name="m4_s2" site1="m4_tip2" site2="m4_b2"/>
    <joint name="m4_lock2" joint1="m4_p2" polycoef="1.0 0 0 0 0"/>
    <connect name="m4_s3" site1="m4_tip3" site2="m4_b3"/>
    <joint name="m4_lock3" joint1="m4_p3" polycoef="1.1 0 0 0 0"/>
  </equality>
  <keyframe>
    <key name="shrm" qpos="-0.1979223988719 0.0018718600629087133 1.1 0.15500227495967683 1.3 -0.15077625007854834 -0.00891385001830944 1.4 1.2489997618487274 0.9949386695037762 0.019582875546853718 0.09853828358286372 0.0019394792896794482 -0.22034591476191176 0.0022930715983820694 1.0 0.1681300839216762 1.2 -0.16356317600549777 -0.01094930874707062 1.3 1.147157023834424 0.993514154986893 0.022317048995087897 0.11146884619368837 0.0025038955805952038 -0.24878708779550718 0.002869162577184455 0.9 0.18372287458706943 1.1 -0.1789021040850233 -0.013823495983923557 1.2 1.044836397656208 0.9913771166611659 0.02597136459901103 0.1283962101529073 0.0033636289671916137 -0.28626900018666 0.003681006260518784 0.8 0.2025720713166032 1.0 -0.1977682381874211 -0.01811575897856013 1.1 0.9417905712022672 0.9879436583768171 0.031119600605414986 0.15157869642513377 0.004774633100828553"/>
  </keyframe>
</mujoco>
