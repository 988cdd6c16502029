"""The envelope of the separated-pair rule's error (src/pair_rule.rs,
ENVELOPE): the n-point product Gauss-Legendre rule (n = 1..6) on pairs of
random convex polygons (3 to 6 vertices, aspect down to 1:20, sizes up to
10:1 apart, tilted up to grazing, each wholly in front of the other), cut
into the same pieces as the crate's rule, in f64, against the 12-point
rule (kept where it is within 1e-10 of the 11-point one). Prints, for
each separation edge, the largest relative error seen at that separation
or farther, rounded up to two digits. Plain Python 3, no packages;
about 15 minutes.

    python3 examples/pair_rule_envelope.py
"""
import math, random, sys
G = {}
def gl(n):
    # Gauss-Legendre on [0,1] via Newton
    xs=[];ws=[]
    for i in range(1,n+1):
        x=math.cos(math.pi*(i-0.25)/(n+0.5))
        for _ in range(100):
            p0,p1=1.0,x
            for k in range(2,n+1):
                p0,p1=p1,((2*k-1)*x*p1-(k-1)*p0)/k
            dp=n*(x*p1-p0)/(x*x-1) if n>1 else 1.0
            if n==1: p1=x
            dx=p1/dp; x-=dx
            if abs(dx)<1e-16: break
        p0,p1=1.0,x
        for k in range(2,n+1):
            p0,p1=p1,((2*k-1)*x*p1-(k-1)*p0)/k
        dp=n*(x*p1-p0)/(x*x-1) if n>1 else 1.0
        xs.append((1-x)/2); ws.append(1/((1-x*x)*dp*dp))
    return list(zip(xs,ws))
def sub(a,b): return (a[0]-b[0],a[1]-b[1],a[2]-b[2])
def add(a,b): return (a[0]+b[0],a[1]+b[1],a[2]+b[2])
def sc(a,s): return (a[0]*s,a[1]*s,a[2]*s)
def dot(a,b): return a[0]*b[0]+a[1]*b[1]+a[2]*b[2]
def cross(a,b): return (a[1]*b[2]-a[2]*b[1],a[2]*b[0]-a[0]*b[2],a[0]*b[1]-a[1]*b[0])
def unit(a): l=math.sqrt(dot(a,a)); return sc(a,1/l)
def pts(v,n,order):
    k=len(v); at=lambda i: v[min(i,k-1)]
    pcs=[[at(0),at(1),at(2),at(3)]]
    if k>4: pcs.append([at(0),at(3),at(4),at(5)])
    out=[]
    r=G.setdefault(order,gl(order))
    for p0,p1,p2,p3 in pcs:
        e1=sub(p1,p0); e2=sub(p3,p0); g=sub(sub(p2,p3),e1)
        for s,ws in r:
            for t,wt in r:
                p=add(add(p0,sc(e1,s)),add(sc(e2,t),sc(g,s*t)))
                ds=add(e1,sc(g,t)); dt=add(e2,sc(g,s))
                out.append((p,ws*wt*dot(n,cross(ds,dt))))
    return out
def Q(a,na,b,nb,order):
    pa=pts(a,na,order); pb=pts(b,nb,order)
    tot=0; area=sum(w for _,w in pa)
    for x,wx in pa:
        for y,wy in pb:
            d=sub(y,x); r2=dot(d,d)
            tot+=wx*wy*dot(na,d)*(-dot(nb,d))/(r2*r2)
    return tot/(math.pi*area)
def frame(n):
    t=(1,0,0) if abs(n[0])<0.9 else (0,1,0)
    u=unit(cross(n,t)); return u,cross(n,u)
def poly(c,n,size,k,asp):
    u,v=frame(n); a=size; b=size*asp; ph=random.uniform(0,6.3)
    return [add(c,add(sc(u,a*math.cos(ph+6.2831853*(i+random.uniform(-.2,.2))/k)),sc(v,b*math.sin(ph+6.2831853*(i+random.uniform(-.2,.2))/k)))) for i in range(k)]
def cen(p): return sc(reduce_add(p),1/len(p))
def reduce_add(p):
    s=(0,0,0)
    for q in p: s=add(s,q)
    return s

rows=[]
def run(seed,N,pick):
    random.seed(seed)
    for it in range(N):
        dirn=unit((random.gauss(0,1),random.gauss(0,1),random.gauss(0,1)))
        tilt=lambda t,a: unit(add(t,sc(unit((random.gauss(0,1),random.gauss(0,1),random.gauss(0,1))),a)))
        na=tilt(dirn,random.choice([random.uniform(0,1.2),random.uniform(1,6)])); nb=tilt(sc(dirn,-1),random.choice([random.uniform(0,1.2),random.uniform(1,6)]))
        sa=random.uniform(.2,1); sb=sa*math.exp(random.uniform(-2.3,2.3))
        a=poly((0,0,0),na,sa,random.randint(3,6),random.choice([1,random.uniform(.05,1)]))
        ca=cen(a); ra=max(math.sqrt(dot(sub(p,ca),sub(p,ca))) for p in a)
        b0=poly((0,0,0),nb,sb,random.randint(3,6),random.choice([1,random.uniform(.05,1)]))
        cb=cen(b0); rb=max(math.sqrt(dot(sub(p,cb),sub(p,cb))) for p in b0)
        sep=pick()
        dist=sep*(ra+rb)
        b=[add(sub(p,cb),add(ca,sc(dirn,dist))) for p in b0]
        # wholly in front of each other
        if min(dot(na,sub(p,a[0])) for p in b)<0 or min(dot(nb,sub(p,b[0])) for p in a)<0: continue
        ref=Q(a,na,b,nb,12); ref2=Q(a,na,b,nb,11)
        if abs(ref-ref2)>1e-10*abs(ref) or ref<=0: continue
        errs=[abs(Q(a,na,b,nb,n)-ref)/ref for n in range(1,7)]
        rows.append([sep]+errs)

modes=[
    ([11,12,13],150,lambda: random.choice([random.uniform(1,2),random.uniform(1,4),math.exp(random.uniform(0,math.log(40))),random.uniform(1,1.3)])),
    ([21,22,23],120,lambda: random.uniform(1,3)),
    ([31,32,33],70,lambda: math.exp(random.uniform(math.log(2.5),math.log(30)))),
    ([41,42],150,lambda: random.choice([random.uniform(1,2),random.uniform(1,4),math.exp(random.uniform(0,math.log(40))),random.uniform(1,1.3)])),
]
def up(x):
    # rounded up to two digits
    if x<=0: return 0.0
    p=10**math.floor(math.log10(x)-1)
    return math.ceil(x/p-1e-9)*p
for seeds,N,pick in modes:
    for seed in seeds:
        run(seed,N,pick)
edges=[1.0,1.1,1.25,1.5,2.0,2.5,3.0,4.0,5.0,7.0,10.0,15.0,20.0]
print(len(rows),'pairs; separation from, pairs, largest |Q(n) - F| / F for n = 1..6')
for e in edges:
    s=[r for r in rows if r[0]>=e]
    print('%5.2f %4d'%(e,len(s)),' '.join('%.1e'%up(max(abs(r[n]) for r in s)) for n in range(1,7)))
