#!/usr/bin/env python3
"""Writes maze.world (to stdout): a 9 x 9 maze of 1 m cells, walls T = 0.15 m thick (3 grid cells, so range
noise lands inside a wall, not in free cells behind it), carved by a seeded recursive backtracker,
then ONE wall opened between the two adjacent cells farthest apart along the corridors, which makes a
single long loop. Usage: python3 data/worlds/make_maze.py > data/worlds/maze.world"""
import random, collections
N=9; L=-4.475; S=1.0; T=0.15
rnd=random.Random(7)
# walls: h[(x,y)] = wall on bottom edge of cell (x,y) (y=0..N), v[(x,y)] = wall on left edge of cell (x,y) (x=0..N)
h={(x,y):True for x in range(N) for y in range(N+1)}
v={(x,y):True for x in range(N+1) for y in range(N)}
adj=collections.defaultdict(list)
def open_between(a,b):
    (x1,y1),(x2,y2)=a,b
    if x1==x2: h[(x1,max(y1,y2))]=False
    else: v[(max(x1,x2),y1)]=False
    adj[a].append(b); adj[b].append(a)
start=(4,4); seen={start}; stack=[start]
while stack:
    c=stack[-1]; x,y=c
    nb=[(x+dx,y+dy) for dx,dy in ((1,0),(-1,0),(0,1),(0,-1)) if 0<=x+dx<N and 0<=y+dy<N and (x+dx,y+dy) not in seen]
    if not nb: stack.pop(); continue
    n=rnd.choice(nb); open_between(c,n); seen.add(n); stack.append(n)
def dist_from(a):
    d={a:0}; q=collections.deque([a])
    while q:
        c=q.popleft()
        for n in adj[c]:
            if n not in d: d[n]=d[c]+1; q.append(n)
    return d
# the closed wall between adjacent cells with the largest tree distance: open it -> one long loop
best=None
for x in range(N):
    for y in range(N):
        for dx,dy in ((1,0),(0,1)):
            a=(x,y); b=(x+dx,y+dy)
            if b[0]>=N or b[1]>=N or b in adj[a]: continue
            d=dist_from(a)[b]
            if best is None or d>best[0]: best=(d,a,b)
loop_cells = best[0] + 1
open_between(best[1],best[2])
out=[]
for y in range(N+1):
    x=0
    while x<N:
        if h[(x,y)]:
            x0=x
            while x<N and h[(x,y)]: x+=1
            out.append('wall %.3f %.3f %.3f %.3f'%(L+x0*S, L+y*S, L+x*S, L+y*S))
        else: x+=1
for x in range(N+1):
    y=0
    while y<N:
        if v[(x,y)]:
            y0=y
            while y<N and v[(x,y)]: y+=1
            out.append('wall %.3f %.3f %.3f %.3f'%(L+x*S, L+y0*S, L+x*S, L+y*S))
        else: y+=1
print("# Maze: 9 x 9 cells of 1 m (corridors %.2f m between %.2f m walls) on centre lines x, y in" % (S - T, T))
print("""# [-4.475, 4.525]; the robot starts at (0, 0) in the centre cell. Carved by a seeded recursive
# backtracker (long winding corridors, few dead ends), then ONE wall opened between the two
# adjacent cells farthest apart along the corridors: the maze has a single loop, and a long one,
# that SLAM must close.
# Written by make_maze.py.""")
print('# loop length (cells):', loop_cells, best[1], best[2])
print('thickness %.2f' % T)
print('\n'.join(out))
