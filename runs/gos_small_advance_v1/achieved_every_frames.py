#!/usr/bin/env python3
# How many --every frames of a gos demos folder sit within 2 cm / 0.2 rad of the keyframe they are
# paired with (the hand from the wrist camera, relative to the keyframe observation's wrist camera
# and reached TCP), and how many of those precede a move without contact or a gripper change.
# usage: achieved_every_frames.py DEMOS_DIR   (canonical episodes 1000-1099; python3, no numpy)
import glob, json, math, os, sys
root = sys.argv[1]
def mm(A,B): return [[sum(A[i][k]*B[k][j] for k in range(4)) for j in range(4)] for i in range(4)]
def inv(M):
    R=[[M[j][i] for j in range(3)] for i in range(3)]; p=[M[i][3] for i in range(3)]
    q=[-sum(R[i][k]*p[k] for k in range(3)) for i in range(3)]
    return [R[0]+[q[0]],R[1]+[q[1]],R[2]+[q[2]],[0,0,0,1]]
def quat_to_R(q):
    x,y,z,w=q
    return [[1-2*(y*y+z*z),2*(x*y-z*w),2*(x*z+y*w)],[2*(x*y+z*w),1-2*(x*x+z*z),2*(y*z-x*w)],[2*(x*z-y*w),2*(y*z+x*w),1-2*(x*x+y*y)]]
def T(R,p): return [R[0]+[p[0]],R[1]+[p[1]],R[2]+[p[2]],[0,0,0,1]]
def ang(Ra,Rb):
    tr=sum(Ra[k][i]*Rb[k][i] for i in range(3) for k in range(3))
    a=math.acos(max(-1,min(1,(tr-1)/2)))
    # 180 deg about the gripper's z: flip columns 0,1 of Rb
    tr2=sum(Ra[k][i]*Rb[k][i]*(-1 if i<2 else 1) for i in range(3) for k in range(3))
    return min(a, math.acos(max(-1,min(1,(tr2-1)/2))))
for task in sorted(os.listdir(root)):
    if not os.path.isdir(f'{root}/{task}'): continue
    tot=near=nearg=0; dists=[]; steps_before=[]
    for ep in sorted(glob.glob(f'{root}/{task}/canonical/episode_1*')):
        m=json.load(open(ep+'/meta.json')); kfs=m['keyframes']; obs=m['observations']
        kf_obs={o['keyframe']:o for o in obs if o['keyframe']>=0}
        for o in obs:
            if o['keyframe']>=0 or o['step']==0: continue
            k=0
            while k<len(kfs) and kfs[k]['step']<=o['step']: k+=1
            if k>=len(kfs) or k not in kf_obs: continue
            tot+=1
            ce=json.load(open(f"{ep}/{o['dir']}/cameras.json"))['wrist']['world_from_camera']
            ck=json.load(open(f"{ep}/{kf_obs[k]['dir']}/cameras.json"))['wrist']['world_from_camera']
            kf=kfs[k]
            Xe=mm(mm(ce,inv(ck)),T(quat_to_R(kf['reached_tcp_quaternion_xyzw']),kf['reached_tcp_position']))
            pt=kf['tcp_position']; d=math.dist([Xe[i][3] for i in range(3)],pt)
            a=ang([r[:3] for r in Xe[:3]],quat_to_R(kf['tcp_quaternion_xyzw']))
            prev_open = kfs[k-1]['gripper_open'] if k>0 else True
            dists.append(d)
            if d<0.02 and a<0.2:
                near+=1; steps_before.append(kf['step']-o['step'])
                if kf['gripper_open']==prev_open and not kf['ignore_collisions']: nearg+=1
    dists.sort()
    print(f'{task}: every-frames {tot}, within 2cm/0.2rad of their label {near} (steps before arrival {sorted(steps_before)[:3]}..{sorted(steps_before)[-3:] if steps_before else ""}), no gripper change & no contact {nearg}; median dist {1000*dists[len(dists)//2]:.0f} mm')
